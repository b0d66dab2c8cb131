#pragma once
// The output folder of one `mps2d run`, guarded so that no run is lost:
//  - checked before the build: a usable path (not through a file, not a
//    dangling symbolic link, not too long for the file system), a usable
//    output.stem, writable, and enough free space to record the run's end;
//  - locked for the whole run: one writer per folder (flock on
//    DIR/.mps2d.lock; the kernel releases it when the process ends in any
//    way, so a crashed run never leaves the folder locked);
//  - never replacing an earlier run without --overwrite: a folder holding
//    an interrupted run (its checkpoint) or a finished one is refused with
//    what is there and both ways on;
//  - holding a reserve of disk space (DIR/.STEM.reserve), given back when
//    the disk fills, so that a run that cannot write its results can still
//    flush what it has, write its checkpoint and record how it ended.
// Everything it made (the lock, the reserve, the folder itself if it made
// it and nothing else was written there) is removed when it goes.
#include <cstdint>
#include <filesystem>
#include <string>

namespace mps2d {

class OutputFolder {
 public:
  /// Space kept free for the end of a run: a final flush, the status
  /// attribute, the checkpoint of `particles` particles (about 530 bytes a
  /// particle with the multigrid solver's state, measured) and the XDMF index.
  static std::uintmax_t reserveBytes(double particles);

  /// Checks the folder (no side effects): InputError naming -o or
  /// output.stem, the value and why it cannot be used.
  static void check(const std::filesystem::path& dir, const std::string& stem);

  /// Makes the folder if needed and takes its lock; refuses (InputError) a
  /// folder another run is writing to, and, unless `resume` or `overwrite`,
  /// one that already holds a run of this stem. With `overwrite`, removes
  /// the old run's checkpoint (the new run's files replace the rest).
  /// Then reserves reserveBytes(particles) of disk; refuses a disk that
  /// cannot hold them.
  OutputFolder(const std::filesystem::path& dir, const std::string& stem, bool resume, bool overwrite,
               double particles);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// Gives the reserved space back to the file system (a write failed);
  /// false if none was held any more.
  bool releaseReserve();
  /// Bytes free for this process on the folder's file system (0 if unknown).
  std::uintmax_t freeBytes() const;

  /// Called when the run is over: the folder is kept even if the run wrote
  /// nothing in it (the caller reported where its results are).
  void keep() { made_folder_ = false; }

 private:
  void takeLock();
  void release();
  std::filesystem::path dir_, lock_, reserve_;
  int lock_fd_ = -1;
  bool made_folder_ = false;
};

/// What a folder holds of a run of this stem, in a sentence ("an
/// interrupted run (checkpoint at t = 0.42 s)", "a completed run", ...);
/// empty if nothing.
std::string describeExistingRun(const std::filesystem::path& dir, const std::string& stem);

}  // namespace mps2d
