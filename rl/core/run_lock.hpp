// RunLock: an exclusive lock on a run directory (flock on <dir>/.lock), held for as long as the
// object lives, so that two processes never train one run directory at once. The kernel drops
// the lock when the process dies, however it dies.
#pragma once

#include <string>

namespace orthorl::rl {

class RunLock {
 public:
  // Creates <dir>/.lock if needed and takes the lock; InputError when another process holds it.
  explicit RunLock(const std::string& dir);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

  // Whether another process holds the lock of dir now (false when dir has no lock file).
  static bool held_elsewhere(const std::string& dir);

 private:
  int fd_ = -1;
};

}  // namespace orthorl::rl
