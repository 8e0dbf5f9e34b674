#pragma once
// One writer per study folder. A StudyFolder is a study's folder held by
// this process: made if needed, locked for the object's life, and holding
// the study's definition (study.json), so that everything written into it
// while it is held belongs to one study and one writer.
//
// The lock is flock(2) on DIR/study.lock, which the kernel releases when the
// holder exits, however it exits (a SIGKILL included); the holder writes its
// process id and host into the file so that a second writer is told who
// holds it. The lock file is never removed: removing it would let a third
// writer lock a new file while a second still holds the old one.
#include <nlohmann/json.hpp>
#include <string>

namespace histvs::sim {

class StudyFolder {
 public:
  // Creates `dir` (createOutputFolder: `option` names it in messages) and
  // takes its lock, or throws ResourceError naming the process that holds
  // it. With a definition, study.json must hold the same study (a rerun
  // resumes it), else InvalidArgument says what differs; a folder without
  // one gets it, written atomically. A null definition keeps no study.json
  // (a command that does not resume).
  StudyFolder(const std::string& dir, const nlohmann::json& definition, const std::string& option = "--out");
  ~StudyFolder();
  StudyFolder(const StudyFolder&) = delete;
  StudyFolder& operator=(const StudyFolder&) = delete;

  const std::string& dir() const { return dir_; }
  // DIR/name.
  std::string path(const std::string& name) const;
  // Removes DIR/name if it is there; throws ResourceError when it cannot.
  void remove(const std::string& name) const;

 private:
  std::string dir_;
  int lock_fd_ = -1;
};

// The sentence that says how two study definitions differ ("seed is 1 in
// study.json and 2 here; ..."), empty when they are equal.
std::string definitionDifference(const nlohmann::json& stored, const nlohmann::json& given);

}  // namespace histvs::sim
