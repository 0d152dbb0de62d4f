#include "sil/sim/sim_clock.hpp"

namespace rdv::sil::sim {

void SimClock::set_frame_start(hal::TimeUs t_us) {
  if (t_us > now_us_) now_us_ = t_us;
}

}  // namespace rdv::sil::sim
