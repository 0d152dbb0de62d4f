// Compiles the HAL headers under firmware warnings; contains no code.
#include "hal/interfaces.hpp"
#include "hal/limits.hpp"
#include "hal/types.hpp"
