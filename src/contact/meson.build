# Sources of the contact geometry: profiles, rigid contact search, Hertz, Kalker,
# equivalent conicity (docs/contact.md; below model in docs/architecture.md's layers).
ro_sources += files(
  'conicity.c',
  'hertz.c',
  'kalker.c',
  'profile.c',
  's1002.c',
  'search.c',
  'setup.c',
  'smooth.c',
  'spline.c',
  'table.c',
  'uic60.c',
  'wheelset.c',
  'write.c',
)
