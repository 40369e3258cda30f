target_sources(saren PRIVATE world.c neighbor.c force.c)
