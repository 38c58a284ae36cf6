#include "apps/mpi_team.hpp"

#include <climits>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <list>
#include <stdexcept>
#include <string>
#include <vector>

#ifdef DECANT_WITH_MPI
#include <mpi.h>
#endif

namespace decant::cli {

namespace {

const char* environment(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : nullptr;
}

// Set by mpirun/mpiexec (Open MPI, MPICH's Hydra) and by srun with --mpi=pmix or pmi2.
bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (environment(name)) return true;
  return false;
}

// The tasks srun started for this step (1 outside Slurm).
long slurm_step_tasks() {
  const char* v = environment("SLURM_STEP_NUM_TASKS");
  return v ? std::strtol(v, nullptr, 10) : 1;
}

#ifdef DECANT_WITH_MPI

class MpiTeam final : public planning::Team {
 public:
  MpiTeam() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  std::string broadcast(const std::string& text) override {
    std::uint64_t length = is_root() ? text.size() : 0;
    MPI_Bcast(&length, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    std::string out = is_root() ? text : std::string(length, '\0');
    for (std::uint64_t at = 0; at < length;) {  // in pieces an int can count
      const int piece = static_cast<int>(std::min<std::uint64_t>(length - at, INT_MAX / 2));
      MPI_Bcast(out.data() + at, piece, MPI_BYTE, 0, MPI_COMM_WORLD);
      at += static_cast<std::uint64_t>(piece);
    }
    return out;
  }

  void send_to_root(int job, const std::string& bytes) override {
    if (bytes.size() > static_cast<std::size_t>(INT_MAX - 8)) throw std::runtime_error("a goal's record is too large");
    std::string message(8, '\0');
    const auto id = static_cast<std::uint64_t>(job);
    for (int k = 0; k < 8; ++k) message[k] = static_cast<char>((id >> (8 * k)) & 0xFF);
    message += bytes;
    outgoing_.push_back(std::move(message));
    requests_.emplace_back();
    MPI_Isend(outgoing_.back().data(), static_cast<int>(outgoing_.back().size()), MPI_BYTE, 0, kResultTag,
              MPI_COMM_WORLD, &requests_.back());
    release_sent();
  }

  std::optional<std::pair<int, std::string>> receive(bool wait) override {
    MPI_Status status;
    if (wait) {
      MPI_Probe(MPI_ANY_SOURCE, kResultTag, MPI_COMM_WORLD, &status);
    } else {
      int arrived = 0;
      MPI_Iprobe(MPI_ANY_SOURCE, kResultTag, MPI_COMM_WORLD, &arrived, &status);
      if (!arrived) return std::nullopt;
    }
    int count = 0;
    MPI_Get_count(&status, MPI_BYTE, &count);
    std::string message(static_cast<std::size_t>(count), '\0');
    MPI_Recv(message.data(), count, MPI_BYTE, status.MPI_SOURCE, kResultTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (message.size() < 8) throw std::runtime_error("MPI: a result arrived without its job number");
    std::uint64_t job = 0;
    for (int k = 0; k < 8; ++k) job |= static_cast<std::uint64_t>(static_cast<unsigned char>(message[k])) << (8 * k);
    return std::make_pair(static_cast<int>(job), message.substr(8));
  }

  void finish_sends() override {
    for (MPI_Request& r : requests_) MPI_Wait(&r, MPI_STATUS_IGNORE);
    requests_.clear();
    outgoing_.clear();
  }

 private:
  static constexpr int kResultTag = 17;

  // Frees the buffers of sends the root has taken (they stay alive until then).
  void release_sent() {
    auto buffer = outgoing_.begin();
    for (auto r = requests_.begin(); r != requests_.end();) {
      int done = 0;
      MPI_Test(&*r, &done, MPI_STATUS_IGNORE);
      if (done) {
        r = requests_.erase(r);
        buffer = outgoing_.erase(buffer);
      } else {
        ++r;
        ++buffer;
      }
    }
  }

  int rank_ = 0, size_ = 1;
  std::list<std::string> outgoing_;
  std::list<MPI_Request> requests_;
};

#endif

}  // namespace

CommandTeam::CommandTeam() {
  if (launched_by_mpi()) {
#ifdef DECANT_WITH_MPI
    team_ = std::make_unique<MpiTeam>();
    if (slurm_step_tasks() > team_->size())
      throw std::invalid_argument("srun started " + std::to_string(slurm_step_tasks()) + " tasks but MPI sees " +
                               std::to_string(team_->size()) + ": run srun with --mpi=pmix");
    return;
#else
    throw std::invalid_argument("started by an MPI launcher, but this decant was built without MPI (DECANT_MPI=OFF)");
#endif
  }
  if (slurm_step_tasks() > 1)
    throw std::invalid_argument("srun started " + std::to_string(slurm_step_tasks()) +
                             " tasks without an MPI plugin: each would write the same files; run srun with "
                             "--mpi=pmix, or mpirun");
}

CommandTeam::~CommandTeam() {
#ifdef DECANT_WITH_MPI
  if (team_) {
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (!finalised) MPI_Finalize();
  }
#endif
}

int CommandTeam::finish(int exit_code) {
#ifdef DECANT_WITH_MPI
  if (team_ && exit_code != 0 && team_->size() > 1) MPI_Abort(MPI_COMM_WORLD, exit_code);
#endif
  return exit_code;
}

}  // namespace decant::cli
