# Helper programs (none yet).
