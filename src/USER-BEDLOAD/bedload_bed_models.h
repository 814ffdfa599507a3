/* -*- c++ -*- ----------------------------------------------------------
   BEDLOAD: the bed geometries of fix bedload/wall as sub-models
   (bedload_submodel.h), selected by the bed style, the first word after
   the style name: `fix ID group bedload/wall <bed style> <coefficients>
   keyword value ...`. Each is a struct with

     using Geometry = ...;             // the geometry class (bedload_bed.h interface:
                                       //   clear_height, first_contact, touching_position,
                                       //   settle, surface)
     static SubModelInfo info();       // bed style keyword, coefficients, usage
     static bool has_grains();         // made of bed grains: needs 'diameter', takes
                                       //   'origin' and 'bedfile'
     static bool random_heights();     // takes 'sigma'
     static std::vector<double> heights(const BedSpec &);  // bed grain heights, if any
     static Geometry make(const BedSpec &, std::vector<double> heights);

   and one line in bedload_submodel_list.h. No LAMMPS headers. C++11.
------------------------------------------------------------------------- */

#ifndef BEDLOAD_BED_MODELS_H
#define BEDLOAD_BED_MODELS_H

#include "bedload_bed.h"
#include "bedload_submodel.h"

#include <climits>
#include <cstdint>
#include <string>
#include <vector>

namespace BEDLOAD {

// What fix bedload/wall knows of the bed when it builds it: its keywords and the box.
struct BedSpec {
  double plane = 0.0;       // mean bed plane (bed grains), or the surface (flat), along y
  double diameter = 0.0;    // bed grain diameter d_b (length)
  double origin = 0.0;      // x of bed grain 0 (length)
  double length = 0.0;      // periodic length of the box along x (length)
  long count = 0;           // bed grains in the periodic length, L / d_b
  double sigma = 0.0;       // standard deviation of the bed grain heights (length)
  CoeffValues coeffs;       // the bed style's own coefficients (e.g. the random seed)
};

// A flat bed: the plane y = plane.
struct BedFlat {
  using Geometry = BedPlane;
  static SubModelInfo info() { return {"flat", 0, nullptr, ""}; }
  static bool has_grains() { return false; }
  static bool random_heights() { return false; }
  static std::vector<double> heights(const BedSpec &) { return std::vector<double>(); }
  static Geometry make(const BedSpec &spec, const std::vector<double> & /*heights*/)
  {
    return BedPlane(spec.plane);
  }
};

// The regular bed: a row of equal bed grains touching each other, centres on the plane.
struct BedRegular {
  using Geometry = BedRow;
  static SubModelInfo info() { return {"regular", 0, nullptr, ""}; }
  static bool has_grains() { return true; }
  static bool random_heights() { return false; }
  static std::vector<double> heights(const BedSpec &spec)
  {
    return std::vector<double>(spec.count, 0.0);
  }
  static Geometry make(const BedSpec &spec, std::vector<double> heights)
  {
    // the spacing is L / n, equal to d_b to within the wall's whole-number check
    return BedRow(spec.origin, spec.length / spec.count, spec.plane, 0.5 * spec.diameter,
                  std::move(heights));
  }
};

// The random bed: the same row, centre heights normal about the plane (random_bed_heights)
// from the seed, so every rank builds the same bed.
struct BedRandom {
  using Geometry = BedRow;
  static SubModelInfo info()
  {
    static const Coeff coeffs[] = {integer_coeff("seed", 1, INT_MAX)};
    return {"random", 1, coeffs,
            "a seed first, an integer from 1 to 2147483647 ('random <seed> diameter <d_b> ...')"};
  }
  static bool has_grains() { return true; }
  static bool random_heights() { return true; }
  static std::vector<double> heights(const BedSpec &spec)
  {
    return random_bed_heights(spec.count, spec.sigma,
                              static_cast<std::uint64_t>(spec.coeffs.number[0]));
  }
  static Geometry make(const BedSpec &spec, std::vector<double> heights)
  {
    return BedRegular::make(spec, std::move(heights));
  }
};

// One geometry object per bed style of the list (only the selected one is built), with
// of(static_cast<const Model *>(nullptr)) to reach the one of a model in templated code.
struct BedGeometries {
#define BEDLOAD_BED_GEOMETRY(Model)              \
  Model::Geometry Model##_geometry;              \
  Model::Geometry &of(const Model *)             \
  {                                              \
    return Model##_geometry;                     \
  }                                              \
  const Model::Geometry &of(const Model *) const \
  {                                              \
    return Model##_geometry;                     \
  }
#include "bedload_submodel_list.h"
#undef BEDLOAD_BED_GEOMETRY
};

// The bed styles, in the order of the list (BED_<Model> indexes them).
enum BedModelIndex {
#define BEDLOAD_BED_GEOMETRY(Model) BED_##Model,
#include "bedload_submodel_list.h"
#undef BEDLOAD_BED_GEOMETRY
  BED_MODEL_COUNT
};

inline const SubModelInfo *bed_models()
{
  static const SubModelInfo models[] = {
#define BEDLOAD_BED_GEOMETRY(Model) Model::info(),
#include "bedload_submodel_list.h"
#undef BEDLOAD_BED_GEOMETRY
  };
  return models;
}

// What the wall's keywords need to know of a bed style at run time.
struct BedModelTraits {
  bool has_grains, random_heights;
};

inline BedModelTraits bed_model_traits(int index)
{
  static const BedModelTraits traits[] = {
#define BEDLOAD_BED_GEOMETRY(Model) {Model::has_grains(), Model::random_heights()},
#include "bedload_submodel_list.h"
#undef BEDLOAD_BED_GEOMETRY
  };
  return traits[index];
}

// The names of the bed styles with a property: "regular and random" (or with another
// last separator: "regular/random").
inline std::string bed_model_names(bool BedModelTraits::*property, const char *last = " and ",
                                   const char *others = ", ")
{
  std::string text;
  int count = 0, total = 0;
  for (int k = 0; k < BED_MODEL_COUNT; k++)
    if (bed_model_traits(k).*property) total++;
  for (int k = 0; k < BED_MODEL_COUNT; k++) {
    if (!(bed_model_traits(k).*property)) continue;
    if (count > 0) text += (count == total - 1) ? last : others;
    text += bed_models()[k].name;
    count++;
  }
  return text;
}

}    // namespace BEDLOAD

#endif
