#include "noisevsl/common/fault_env.h"

#include <sys/mman.h>

#include <atomic>
#include <new>

namespace noisevsl {

struct FaultEnv::Shared {
  std::atomic<int> count[kEnvOps];
  std::atomic<int> fired;
};

FaultEnv::FaultEnv(Fault fault) : fault_(fault) {
  void* page =
      ::mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (page != MAP_FAILED) {
    shared_ = new (page) Shared;
    for (auto& c : shared_->count) c.store(0);
    shared_->fired.store(0);
  }
  posix_ = NewPosixEnv(&FaultEnv::Hook, this);
}

FaultEnv::~FaultEnv() {
  if (shared_ != nullptr) {
    shared_->~Shared();
    ::munmap(shared_, sizeof(Shared));
  }
}

int FaultEnv::Hook(EnvOp op, void* context) {
  auto* self = static_cast<FaultEnv*>(context);
  if (self->shared_ == nullptr) return 0;
  const int n = self->shared_->count[static_cast<int>(op)].fetch_add(1) + 1;
  if (op != self->fault_.op || self->fault_.nth <= 0) return 0;
  if (n == self->fault_.nth || (self->fault_.sticky && n > self->fault_.nth)) {
    self->shared_->fired.store(1);
    return self->fault_.err;
  }
  return 0;
}

int FaultEnv::count(EnvOp op) const {
  return shared_ == nullptr ? 0 : shared_->count[static_cast<int>(op)].load();
}
bool FaultEnv::fired() const { return shared_ != nullptr && shared_->fired.load() != 0; }

Result<std::string> FaultEnv::ReadFile(const std::string& path) { return posix_->ReadFile(path); }
Status FaultEnv::WriteFileAtomic(const std::string& path, std::string_view contents) {
  return posix_->WriteFileAtomic(path, contents);
}
Status FaultEnv::CreateDirs(const std::string& path) { return posix_->CreateDirs(path); }
bool FaultEnv::FileExists(const std::string& path) { return posix_->FileExists(path); }
Status FaultEnv::RemoveFile(const std::string& path) { return posix_->RemoveFile(path); }
Status FaultEnv::RemoveTree(const std::string& path) { return posix_->RemoveTree(path); }
double FaultEnv::NowSeconds() { return posix_->NowSeconds(); }

}  // namespace noisevsl
