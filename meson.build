project('railopt', 'c',
  version: '0.1.0',
  license: 'BSD-3-Clause',
  meson_version: '>=1.0',
  default_options: [
    'c_std=c11',
    'warning_level=3',
    'buildtype=debugoptimized',
  ])

cc = meson.get_compiler('c')
add_project_arguments('-D_POSIX_C_SOURCE=200809L', language: 'c')

# -Dfuzz=true: the whole library carries libFuzzer's coverage instrumentation, for the
# fuzz target of tests/fuzz (clang only; docs/robustness.md).
if get_option('fuzz')
  if cc.get_id() != 'clang'
    error('-Dfuzz=true needs clang (CC=clang-14 meson setup ...)')
  endif
  add_project_arguments('-fsanitize=fuzzer-no-link', language: 'c')
endif

# ---- dependencies (all from Debian packages; tools/setup installs them) ----
m_dep = cc.find_library('m')
ipopt_dep = dependency('ipopt')
inih_dep = dependency('inih')
cjson_dep = dependency('libcjson')
cunit_dep = dependency('cunit', required: get_option('tests'))

# SuiteSparse 5.12 ships no pkg-config files.
ss_inc = include_directories('/usr/include/suitesparse')
klu_dep = declare_dependency(
  dependencies: [cc.find_library('klu'), cc.find_library('amd'),
                 cc.find_library('colamd'), cc.find_library('btf'),
                 cc.find_library('suitesparseconfig')],
  include_directories: ss_inc)
cxsparse_dep = declare_dependency(
  dependencies: [cc.find_library('cxsparse')],
  include_directories: ss_inc)

# SUNDIALS 6.4 ships no pkg-config files either.
sundials_dep = declare_dependency(dependencies: [
  cc.find_library('sundials_cvodes'),
  cc.find_library('sundials_nvecserial'),
  cc.find_library('sundials_sunmatrixdense'),
  cc.find_library('sundials_sunmatrixsparse'),
  cc.find_library('sundials_sunlinsoldense'),
  cc.find_library('sundials_sunlinsolklu'),
  cc.find_library('sundials_sunnonlinsolnewton'),
  cc.find_library('sundials_generic'),
])

gsl_dep = dependency('gsl')

thread_dep = dependency('threads')
ro_deps = [m_dep, thread_dep, ipopt_dep, inih_dep, cjson_dep, klu_dep, cxsparse_dep,
           sundials_dep, gsl_dep]

# include/ (the public headers, and the generated railopt/version.h in the build tree)
# is all a client of the library sees; src/ holds the private *_impl.h headers.
public_inc = include_directories('include')
internal_inc = include_directories('include', 'src')
subdir('include/railopt')

# ---- the library: one subdir per pipeline stage ----
ro_sources = []
subdir('src/util')
subdir('src/geometry')
subdir('src/contact')
subdir('src/model')
subdir('src/problem')
subdir('src/transcription')
subdir('src/nlp')
subdir('src/benchmarks')
subdir('src/verify')
subdir('src/pipeline')
subdir('src/report')

# Every source is compiled once, into a static archive that is not installed: the
# tests that need internals (private headers, file-local structs) link it.  The shared
# librailopt is linked from the same objects and exports only the public API: the
# sources are compiled with hidden visibility and src/util/export.h, included first,
# gives the declarations of include/railopt/ default visibility (docs/architecture.md,
# "Public surface"; checked by the test `exports`).
ro_internal = static_library('railopt_internal', ro_sources, version_h,
  include_directories: internal_inc,
  dependencies: ro_deps,
  c_args: ['-fvisibility=hidden',
           '-include', meson.project_source_root() / 'src' / 'util' / 'export.h'],
  pic: true,
  install: false)

librailopt = shared_library('railopt',
  objects: ro_internal.extract_all_objects(recursive: false),
  dependencies: ro_deps,
  version: meson.project_version(),
  install: true)

# Clients of the public API (the CLI, the benchmarks, most tests): include/ only.
railopt_dep = declare_dependency(link_with: librailopt,
  include_directories: public_inc, sources: version_h)
# Tests of internals: the static archive and src/.
railopt_internal_dep = declare_dependency(link_with: ro_internal,
  include_directories: internal_inc, dependencies: ro_deps, sources: version_h)

install_subdir('include/railopt', install_dir: get_option('includedir'),
  exclude_files: ['version.h.in', 'meson.build'])

pkg = import('pkgconfig')
pkg.generate(librailopt,
  name: 'railopt',
  description: 'Optimum railway transition curves by direct collocation',
  subdirs: [],
  requires_private: ['ipopt', 'inih', 'libcjson', 'gsl'])

# ---- the command-line tool: one more client of the public API ----
subdir('src/cli')

# ---- tests and benchmarks ----
if cunit_dep.found()
  subdir('tests')
endif
subdir('bench')
