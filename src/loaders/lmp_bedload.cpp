/* ----------------------------------------------------------------------
   lmp_bedload: LAMMPS with the BEDLOAD styles registered.

   The main program of LAMMPS 29Sep2021 (src/main.cpp), linked to
   libbedload.so ahead of liblammps. The styles are registered by
   libbedload's LAMMPS::post_create() hook (bedload_hooks.cpp) inside
   `new LAMMPS`, before the command line's -restart2data or -pk run and
   again after `clear`; its LAMMPS::help() hook lists them under -h. So all
   command-line flags, output and parallel runs (mpirun -np N lmp_bedload
   -in in.x) are those of lmp.
------------------------------------------------------------------------- */

#include "bedload_register.h"

#include "accelerator_kokkos.h"
#include "input.h"
#include "lammps.h"
#include "lmppython.h"
#include "utils.h"

#if defined(LAMMPS_EXCEPTIONS)
#include "exceptions.h"
#endif

#include <cstdio>
#include <cstdlib>
#include <mpi.h>

using namespace LAMMPS_NS;

namespace {
void run(int argc, char **argv, MPI_Comm comm)
{
  auto *lammps = new LAMMPS(argc, argv, comm);
  // The hook has registered already; this call is what keeps libbedload.so linked in
  // (and loaded before liblammps) even where the linker drops unused libraries.
  BEDLOAD::register_styles(lammps);
  lammps->input->file();
  delete lammps;
}

void finalize_libraries()
{
  KokkosLMP::finalize();
  Python::finalize();
}
}    // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  MPI_Comm lammps_comm = MPI_COMM_WORLD;

  try {
    run(argc, argv, lammps_comm);
#ifdef LAMMPS_EXCEPTIONS
  } catch (LAMMPSAbortException &ae) {
    finalize_libraries();
    MPI_Abort(ae.universe, 1);
  } catch (LAMMPSException &e) {
    finalize_libraries();
    MPI_Barrier(lammps_comm);
    MPI_Finalize();
    exit(1);
#endif
  } catch (fmt::format_error &fe) {
    fprintf(stderr, "fmt::format_error: %s\n", fe.what());
    finalize_libraries();
    MPI_Abort(MPI_COMM_WORLD, 1);
    exit(1);
  }
  finalize_libraries();
  MPI_Barrier(lammps_comm);
  MPI_Finalize();
  return 0;
}
