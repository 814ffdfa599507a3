/* ----------------------------------------------------------------------
   BEDLOAD: per-atom state of the BEDLOAD fixes (grow, migrate, restart)
------------------------------------------------------------------------- */

#include "fix_bedload_peratom.h"

#include "atom.h"
#include "memory.h"

using namespace LAMMPS_NS;

FixBedloadPerAtom::FixBedloadPerAtom(LAMMPS *lmp, int narg, char **arg, int columns) :
    Fix(lmp, narg, arg), peratom(nullptr), ncolumns(columns), nmax_peratom(0)
{
  restart_peratom = 1;
  peratom_flag = 1;
  size_peratom_cols = ncolumns == 1 ? 0 : ncolumns;
  peratom_freq = 1;
  FixBedloadPerAtom::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
}

FixBedloadPerAtom::~FixBedloadPerAtom()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(peratom);
}

void FixBedloadPerAtom::grow_arrays(int nmax)
{
  memory->grow(peratom, nmax, ncolumns, "bedload:peratom");
  nmax_peratom = nmax;
  // one column: a per-atom vector (the rows are contiguous)
  if (ncolumns == 1)
    vector_atom = nmax > 0 ? &peratom[0][0] : nullptr;
  else
    array_atom = peratom;
}

void FixBedloadPerAtom::copy_arrays(int i, int j, int /*delflag*/)
{
  for (int k = 0; k < ncolumns; k++) peratom[j][k] = peratom[i][k];
}

int FixBedloadPerAtom::pack_exchange(int i, double *buf)
{
  for (int k = 0; k < ncolumns; k++) buf[k] = peratom[i][k];
  return ncolumns;
}

int FixBedloadPerAtom::unpack_exchange(int nlocal, double *buf)
{
  for (int k = 0; k < ncolumns; k++) peratom[nlocal][k] = buf[k];
  return ncolumns;
}

int FixBedloadPerAtom::pack_restart(int i, double *buf)
{
  buf[0] = ncolumns + 1;
  for (int k = 0; k < ncolumns; k++) buf[k + 1] = peratom[i][k];
  return ncolumns + 1;
}

void FixBedloadPerAtom::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  for (int k = 0; k < ncolumns; k++) peratom[nlocal][k] = extra[nlocal][m++];
}

int FixBedloadPerAtom::size_restart(int /*nlocal*/)
{
  return ncolumns + 1;
}

int FixBedloadPerAtom::maxsize_restart()
{
  return ncolumns + 1;
}

double FixBedloadPerAtom::peratom_memory() const
{
  return static_cast<double>(nmax_peratom) * ncolumns * sizeof(double);
}
