// The traffic layer's parameter defaults (traffic/params.h).
#include "noisevsl/traffic/params.h"

namespace noisevsl::traffic {

std::vector<VehicleClassSpec> PaperClasses() {
  using acoustics::Category;
  return {{Category::k1, "passenger", 4.5, 200, 1, 1},
          {Category::k2, "truck", 8.0, 80, 1, 1},
          {Category::k3, "trailer", 16.5, 80, 1, 1},
          {Category::k4b, "motorcycle", 2.2, 200, 1, 1}};
}

std::vector<DriverProfile> PaperProfiles() {  // assumptions: docs/demand.md (driver profiles)
  DriverProfile c{"conservative", 0.3, 0.95, 0.05, 1.6, 3.0, 2.0, 4.0, 0.6, 0.5, 2, 1, 0.8};
  DriverProfile n{"normal", 0.5, 1.02, 0.07, 1.2, 2.5, 2.6, 4.5, 0.5, 1, 1, 0.8, 1};
  DriverProfile a{"aggressive", 0.2, 1.12, 0.07, 1.0, 1.5, 3.2, 5.0, 0.3, 2, 0.3, 0.3, 1.5};
  return {c, n, a};
}

}  // namespace noisevsl::traffic
