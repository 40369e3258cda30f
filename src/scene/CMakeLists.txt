target_sources(saren PRIVATE repose.c)
