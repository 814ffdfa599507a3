/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: the one list of the package's sub-models (bedload_submodel.h),
   by kind, in the order their keywords are listed in messages. A style
   expands the kinds it uses with its own macro:

   BEDLOAD_FLOW_PROFILE(Struct)  fix bedload/drag, keyword flow  (bedload_flow.h)
   BEDLOAD_DRAG_LAW(Struct)      fix bedload/drag, keyword drag  (bedload_drag_law.h)
   BEDLOAD_BED_GEOMETRY(Struct)  fix bedload/wall, bed style     (bedload_bed_models.h)

   A new sub-model is its struct, one line here, its unit tests and its doc.
------------------------------------------------------------------------- */

#ifdef BEDLOAD_FLOW_PROFILE
BEDLOAD_FLOW_PROFILE(FlowNone)
BEDLOAD_FLOW_PROFILE(FlowUniform)
BEDLOAD_FLOW_PROFILE(FlowLog)
BEDLOAD_FLOW_PROFILE(FlowVariable)
#endif

#ifdef BEDLOAD_DRAG_LAW
BEDLOAD_DRAG_LAW(DragLinear)
BEDLOAD_DRAG_LAW(DragDallavalle)
#endif

#ifdef BEDLOAD_BED_GEOMETRY
BEDLOAD_BED_GEOMETRY(BedFlat)
BEDLOAD_BED_GEOMETRY(BedRegular)
BEDLOAD_BED_GEOMETRY(BedRandom)
#endif
