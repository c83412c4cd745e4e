#pragma once

#include "illum/light/incident.h"

namespace illum {

// The `attenuation` key of point and spot lights: [k_c, k_l, k_q] >= 0, not
// all zero (f_att would be infinite everywhere).
Attenuation parse_attenuation(JsonObject& keys);

}  // namespace illum
