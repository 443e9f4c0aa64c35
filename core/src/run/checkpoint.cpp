// A run's checkpoint: every piece of state that the next generation depends on, as bytes.
//
//   magic "ALACKPT1" | u32 format version | u64 seed | i32 run | i32 generation
//   | u8 finished | u8 solved | 4 x u64 random state | u64 population size | u64 genome length
//   | genes (P x L doubles) | fitness (P x i32) | best: i32 fitness, i32 generation, L doubles
//   | version 2 only: u64 n, n bytes of optimiser state (optimiser.hpp)
//   | u64 FNV-1a hash of everything before it
//
// The paper's GA has no state beyond its population, so its checkpoints stay version 1, byte
// for byte what they were; every other optimiser writes version 2. Either version is refused
// by a job of the other kind.
//
// Numbers are stored in the machine's byte order (x86-64: little-endian).
#include <cstring>
#include <string>

#include "ala/evolve/optimiser.hpp"
#include "ala/input/input_error.hpp"
#include "ala/network/network_shape.hpp"
#include "ala/run/run.hpp"

namespace ala {
namespace {

constexpr char kMagic[8] = {'A', 'L', 'A', 'C', 'K', 'P', 'T', '1'};
constexpr std::uint32_t kGaVersion = 1;
constexpr std::uint32_t kOptimiserVersion = 2;

std::uint32_t version_for(const JobConfig& c) {
  return c.optimiser.kind == OptimiserKind::ga ? kGaVersion : kOptimiserVersion;
}

std::uint64_t fnv1a(const std::uint8_t* p, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    put_bytes(&v, sizeof v);
  }
  void put_bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    out.insert(out.end(), b, b + n);
  }
  std::vector<std::uint8_t> out;
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
  template <class T>
  T get() {
    T v;
    get_bytes(&v, sizeof v);
    return v;
  }
  void get_bytes(void* p, std::size_t n) {
    if (n > in_.size() - pos_) throw InputError("checkpoint", "is truncated");
    std::memcpy(p, in_.data() + pos_, n);
    pos_ += n;
  }
  std::size_t position() const { return pos_; }
  // REQUIRES: n bytes are left.
  void skip(std::size_t n) { pos_ += n; }

 private:
  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
};

}  // namespace

struct CheckpointCodec {
  static std::vector<std::uint8_t> encode(const Run& r) {
    Writer w;
    w.put_bytes(kMagic, sizeof kMagic);
    const std::uint32_t version = version_for(*r.config_);
    w.put(version);
    w.put(r.seed_);
    w.put(std::int32_t(r.index_));
    w.put(std::int32_t(r.generation_));
    w.put(std::uint8_t(r.finished_));
    w.put(std::uint8_t(r.solved_));
    w.put(r.rng_.state());
    w.put(std::uint64_t(r.population_.size()));
    w.put(std::uint64_t(r.population_.length));
    w.put_bytes(r.population_.genes.data(), r.population_.genes.size() * sizeof(double));
    w.put_bytes(r.population_.fitness.data(), r.population_.fitness.size() * sizeof(int));
    w.put(std::int32_t(r.best_.fitness));
    w.put(std::int32_t(r.best_.generation));
    std::vector<double> best = r.best_.genes;
    best.resize(r.population_.length, 0.0);
    w.put_bytes(best.data(), best.size() * sizeof(double));
    if (version == kOptimiserVersion) {
      StateWriter state;
      r.optimiser_->save(state);
      w.put(std::uint64_t(state.out.size()));
      w.put_bytes(state.out.data(), state.out.size());
    }
    w.put(fnv1a(w.out.data(), w.out.size()));
    return std::move(w.out);
  }

  static Run decode(std::shared_ptr<const JobConfig> config, int index,
                    std::span<const std::uint8_t> bytes) {
    Run r(config, index);  // the expected shape; its fresh state is overwritten below
    Reader in(bytes);
    char magic[8];
    in.get_bytes(magic, sizeof magic);
    if (std::memcmp(magic, kMagic, sizeof magic) != 0)
      throw InputError("checkpoint", "is not an ALA run checkpoint");
    const std::uint32_t version = version_for(*config);
    if (const auto v = in.get<std::uint32_t>(); v != version) {
      if (v == kGaVersion || v == kOptimiserVersion)
        throw InputError(
            "checkpoint",
            "was made by " + std::string(v == kGaVersion ? "the paper's GA" : "another optimiser") +
                ", not by this job's optimiser (" + to_string(config->optimiser.kind) + ")");
      throw InputError("checkpoint", "has format version " + std::to_string(v) +
                                         ", this build reads versions " +
                                         std::to_string(kGaVersion) + " and " +
                                         std::to_string(kOptimiserVersion));
    }
    if (bytes.size() < sizeof(std::uint64_t) ||
        fnv1a(bytes.data(), bytes.size() - sizeof(std::uint64_t)) != [&] {
          std::uint64_t h;
          std::memcpy(&h, bytes.data() + bytes.size() - sizeof h, sizeof h);
          return h;
        }())
      throw InputError("checkpoint", "is corrupt (its checksum does not match)");
    if (in.get<std::uint64_t>() != r.seed_ || in.get<std::int32_t>() != index)
      throw InputError("checkpoint", "belongs to another run or seed");
    r.generation_ = in.get<std::int32_t>();
    r.finished_ = in.get<std::uint8_t>() != 0;
    r.solved_ = in.get<std::uint8_t>() != 0;
    r.rng_ = Random::from_state(in.get<Random::State>());
    if (in.get<std::uint64_t>() != r.population_.size() ||
        in.get<std::uint64_t>() != r.population_.length)
      throw InputError("checkpoint", "was made for another population size or network");
    in.get_bytes(r.population_.genes.data(), r.population_.genes.size() * sizeof(double));
    in.get_bytes(r.population_.fitness.data(), r.population_.fitness.size() * sizeof(int));
    r.best_.fitness = in.get<std::int32_t>();
    r.best_.generation = in.get<std::int32_t>();
    r.best_.genes.resize(r.population_.length);
    in.get_bytes(r.best_.genes.data(), r.best_.genes.size() * sizeof(double));
    if (r.best_.fitness == kUnknownFitness) r.best_.genes.clear();
    if (version == kOptimiserVersion) {
      const auto size = in.get<std::uint64_t>();
      if (size > bytes.size() - in.position()) throw InputError("checkpoint", "is truncated");
      StateReader state(bytes.subspan(in.position(), std::size_t(size)));
      r.optimiser_->load(state);
      state.finish();
      in.skip(std::size_t(size));
    }
    if (in.position() + sizeof(std::uint64_t) != bytes.size())
      throw InputError("checkpoint", "has trailing bytes");
    return r;
  }
};

std::vector<std::uint8_t> Run::checkpoint() const { return CheckpointCodec::encode(*this); }

bool Run::at_limit() const {
  return finished_ && generation_ >= config_->ga.max_generations &&
         !(solved_ && config_->stop_when_solved != StopWhenSolved::never);
}

std::vector<std::uint8_t> Run::continuation() const {
  // A copy through the codec (a run holds its optimiser by pointer), bred as the last generation
  // would have been: the random, optimiser and population state are the ones it left.
  Run next = CheckpointCodec::decode(config_, index_, CheckpointCodec::encode(*this));
  next.restored();
  next.finished_ = false;
  next.breed();
  return CheckpointCodec::encode(next);
}

std::uint64_t Run::checkpoint_size(const JobConfig& config) {
  // The layout at the top of this file, field by field.
  constexpr std::uint64_t kHeader = sizeof kMagic + sizeof(std::uint32_t) + sizeof(std::uint64_t) +
                                    2 * sizeof(std::int32_t) + 2 + sizeof(Random::State) +
                                    2 * sizeof(std::uint64_t);
  const std::uint64_t p = std::uint64_t(config.ga.population);
  const std::uint64_t l = genome_length(config.network);
  return kHeader + p * l * sizeof(double) + p * sizeof(int) + 2 * sizeof(std::int32_t) +
         l * sizeof(double) + sizeof(std::uint64_t);
}

Run Run::restore(std::shared_ptr<const JobConfig> config, int index,
                 std::span<const std::uint8_t> checkpoint) {
  Run r = CheckpointCodec::decode(std::move(config), index, checkpoint);
  r.restored();
  return r;
}

}  // namespace ala
