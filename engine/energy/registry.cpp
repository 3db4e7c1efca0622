// The registered energy terms: the step problem sums them in this order and the
// derivative checker checks each. A new term: its file, and one line here.
#include "energy/cable.hpp"
#include "energy/contact.hpp"
#include "energy/damping.hpp"
#include "energy/elastic.hpp"
#include "energy/energy_term.hpp"
#include "energy/inertia.hpp"

namespace sinew {

const std::vector<const EnergyTerm*>& energy_terms() {
  static const std::vector<const EnergyTerm*> terms = {
      &elastic_term(), &cable_term(), &cable_tension_term(), &contact_term(), &gravity_term(), &inertia_term(),
      &damping_term(),
  };
  return terms;
}

}  // namespace sinew
