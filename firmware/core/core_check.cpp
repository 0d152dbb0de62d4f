// Compiles every core header alone under firmware warnings (they are header-only).
#include "firmware/core/capacity.hpp"
#include "firmware/core/fmath.hpp"
#include "firmware/core/math.hpp"
#include "firmware/core/ring_buffer.hpp"
#include "firmware/core/rng.hpp"
#include "firmware/core/static_vector.hpp"
#include "firmware/core/status.hpp"
#include "firmware/core/text.hpp"
