/* ----------------------------------------------------------------------
   BEDLOAD: hooks into liblammps 29Sep2021 that register the styles in every
   LAMMPS instance, from its start-up on, and list them in the help text.

   Debian's liblammps calls its own exported functions through its PLT, so a
   definition in a library loaded before liblammps (libbedload.so: lmp_bedload
   links it first, and the Python module loads it before `lammps`) takes
   their place. Each hook below does one thing more and then forwards to
   liblammps's own definition, found with dlsym(RTLD_NEXT):

   - LAMMPS::post_create(): LAMMPS calls it right after it made the style maps,
     in its constructor and in `clear`. Registering here, and not after
     `new LAMMPS`, is what lets `-restart2data`/`-r2data` (which runs
     read_restart and write_data inside the constructor) and `-pk` read a
     restart or run commands that name the BEDLOAD styles, and what keeps the
     styles across `clear`.
   - LAMMPS::help(): `-h` prints the styles compiled into liblammps (from its
     style_*.h, not from the maps) and exits in the constructor; the hook adds
     the BEDLOAD styles to the "Fix styles" and "Pair styles" sections.
   - Input::clear(): only counts, so that tests can tell the hooks are active.

   The command line stays LAMMPS's own: nothing here reads argv.
------------------------------------------------------------------------- */

#include "bedload_compat.h"
#include "bedload_register.h"

#include "input.h"
#include "lammps.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <dlfcn.h>
#include <string>
#include <vector>

#if BEDLOAD_LAMMPS_VERSION != 20210929
#error "bedload_hooks.cpp hooks into LAMMPS 29Sep2021 only (mangled names, help layout)"
#endif

using namespace LAMMPS_NS;

namespace {
int clear_count = 0;

// liblammps's own definition of a member function void Class::f(), called with `this` first.
template <class Class> void (*liblammps(const char *mangled))(Class *)
{
  void *function = dlsym(RTLD_NEXT, mangled);
  if (!function) {
    fprintf(stderr, "BEDLOAD: %s not found after libbedload.so: %s\n", mangled, dlerror());
    abort();
  }
  return reinterpret_cast<void (*)(Class *)>(function);
}

// The help section that starts with the line `heading` (LAMMPS's print_style() layout: a
// blank line, then rows of names padded to multiples of 16 columns, then a blank line),
// with `names` inserted in alphabetical place among LAMMPS's own and the rows laid out anew.
std::string add_to_section(const std::string &help, const std::string &heading,
                           const std::vector<std::string> &names)
{
  const auto start = help.find("\n" + heading);
  if (start == std::string::npos) return help;
  const auto body = help.find('\n', start + 1);    // end of the heading line
  const auto end = help.find("\n\n", body + 1);
  if (body == std::string::npos || end == std::string::npos) return help;

  std::vector<std::string> styles;
  std::string::size_type at = body, next;
  while ((at = help.find_first_not_of(" \n", at)) < end) {
    next = std::min(help.find_first_of(" \n", at), end);
    styles.push_back(help.substr(at, next - at));
    at = next;
  }
  for (const auto &name : names) {
    auto place = styles.begin();
    while (place != styles.end() && *place < name) ++place;
    if (place == styles.end() || *place != name) styles.insert(place, name);
  }

  std::string rows;
  int pos = 80;
  for (const auto &style : styles) {
    const int len = static_cast<int>(style.size());
    if (pos + len > 80) {
      rows += '\n';
      pos = 0;
    }
    const int width = std::min(16 * (len / 16 + 1), 80);
    rows += style + std::string(std::max(width - len, 0), ' ');
    pos += width;
  }
  return help.substr(0, body + 1) + rows + help.substr(end);
}
}    // namespace

namespace LAMMPS_NS {

void LAMMPS::post_create()
{
  BEDLOAD::register_styles(this);
  static const auto own = liblammps<LAMMPS>("_ZN9LAMMPS_NS6LAMMPS11post_createEv");
  own(this);
}

void LAMMPS::help()
{
  // LAMMPS's help writes to `screen`; with Open MPI it never pipes to a pager.
  static const auto own = liblammps<LAMMPS>("_ZN9LAMMPS_NS6LAMMPS4helpEv");
  FILE *const out = screen;
  FILE *text = tmpfile();
  if (!text) {
    own(this);
    return;
  }
  screen = text;
  own(this);
  screen = out;

  std::string help;
  rewind(text);
  for (int c; (c = fgetc(text)) != EOF;) help += static_cast<char>(c);
  fclose(text);

  std::vector<std::string> fixes, pairs;
#define BEDLOAD_FIX(name, Class, info) fixes.emplace_back(name);
#define BEDLOAD_PAIR(name, Class, info) pairs.emplace_back(name);
#include "bedload_style_list.h"
#undef BEDLOAD_FIX
#undef BEDLOAD_PAIR
  help = add_to_section(add_to_section(help, "* Fix styles", fixes), "* Pair styles", pairs);
  fputs(help.c_str(), out);
}

void Input::clear()
{
  static const auto own = liblammps<Input>("_ZN9LAMMPS_NS5Input5clearEv");
  own(this);    // destroy, create, post_create(): the hook above registers again
  ++clear_count;
}

}    // namespace LAMMPS_NS

// How often `clear` ran through the hooks in this process: lets tests tell they are active.
extern "C" int bedload_clear_hook_count()
{
  return clear_count;
}
