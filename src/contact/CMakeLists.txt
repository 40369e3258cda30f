target_sources(saren PRIVATE bridge.c)
