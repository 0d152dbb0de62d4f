// Compiles the scheduler header alone under firmware warnings.
#include "firmware/sched/scheduler.hpp"
