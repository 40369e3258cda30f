# climate
target_sources(saren PRIVATE orbit.c sun.c site.c)
