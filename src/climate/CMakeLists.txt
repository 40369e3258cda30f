# climate
target_sources(saren PRIVATE orbit.c sun.c site.c)
target_sources(saren PRIVATE bridge_law.c column.c cvode.c forcing.c linalg.c)
# linalg.c: element-wise loops over vectors that may alias (z == y is CVODE's usual call);
# -O3 lets GCC vectorise them behind a run-time overlap check. Element-wise results are
# unchanged (no reassociation: the reductions stay in index order).
set_source_files_properties(linalg.c PROPERTIES COMPILE_OPTIONS "-O3")
