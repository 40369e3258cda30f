target_sources(saren PRIVATE repose.c tilt.c)
