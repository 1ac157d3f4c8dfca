// The demand layer's parameter defaults (demand/params.h).
#include "noisevsl/demand/params.h"

namespace noisevsl::demand {

std::map<std::string, std::string> DefaultClassMap() {
  return {{"Pkw", "1"}, {"Lfw", "1"}, {"PmA", "1"},  {"LoA", "2"},
          {"Bus", "2"}, {"Lzg", "3"}, {"Mot", "4b"}, {"Son", "share"}};
}

std::map<std::string, std::string> DefaultStationClassMap() {
  return {{"P", "1"}, {"L1", "2"}, {"L2", "3"}, {"K", "4b"}};
}

}  // namespace noisevsl::demand
