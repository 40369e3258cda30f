# climate
target_sources(saren PRIVATE orbit.c sun.c site.c)
target_sources(saren PRIVATE bridge_law.c column.c cvode.c forcing.c)
