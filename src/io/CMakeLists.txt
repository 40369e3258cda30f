target_sources(saren PRIVATE common.c config.c ncout.c)
