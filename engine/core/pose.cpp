// Geometry is header-only; this unit keeps the core library non-empty for the linker.
#include "engine/core/geometry.h"
