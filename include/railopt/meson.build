# version.h from version.h.in: the version macros from project(version: ...).
ver = meson.project_version().split('.')
version_conf = configuration_data()
version_conf.set('MAJOR', ver[0])
version_conf.set('MINOR', ver[1])
version_conf.set('PATCH', ver[2])
version_conf.set('VERSION', meson.project_version())
version_h = configure_file(input: 'version.h.in', output: 'version.h',
  configuration: version_conf,
  install: true, install_dir: get_option('includedir') / 'railopt')
