// phm::fleet — run-to-failure fleets from files: folders of vibration snapshots (FEMTO layout)
// and long per-unit tables, into prognostics::Fleet feature histories. See docs/fleet.md.
#ifndef PHM_FLEET_HPP
#define PHM_FLEET_HPP

#include <phm/fleet/physics.hpp>
#include <phm/fleet/snapshots.hpp>
#include <phm/fleet/table.hpp>

#endif  // PHM_FLEET_HPP
