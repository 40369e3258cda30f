# climate
target_sources(saren PRIVATE orbit.c sun.c site.c)
target_sources(saren PRIVATE bridge_law.c column.c cvode.c forcing.c linalg.c)
# linalg.c: element-wise loops over vectors that may alias (z == y is CVODE's usual call);
# -O3 lets GCC vectorise them behind a run-time overlap check. Element-wise results are
# unchanged (no reassociation: the reductions stay in index order).
# (TARGET_DIRECTORY: the target saren is defined in the top directory, where a plain
# source property set here would not be seen)
set_source_files_properties(linalg.c TARGET_DIRECTORY saren PROPERTIES COMPILE_OPTIONS "-O3")
