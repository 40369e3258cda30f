# coupling
