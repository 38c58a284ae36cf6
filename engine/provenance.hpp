// Engine: where a run's numbers came from. `decant --version` prints the build (version,
// git commit, compiler and flags, SIMD paths compiled in); every output folder gets a
// provenance.json with that, the command line, the host's CPU and SIMD path, the thread
// and rank counts and the start and end times. provenance.json differs between any two
// runs (times, host), so it is never among the byte-identical files.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace decant {

// The lines of `decant --version`.
std::string version_text();
// The build as JSON: version, git_commit ("" outside a checkout), compiler, flags, simd_paths.
nlohmann::json build_info();

// The command line, recorded once by main() for provenance.json.
void record_command_line(int argc, char** argv);

// The current time as ISO 8601 UTC ("2026-01-31T12:00:00Z").
std::string utc_now();

// provenance.json: the build, the command line, the host (name, CPU model, SIMD path and
// the paths it runs), threads and ranks, start and end ("" while the run goes on).
nlohmann::json provenance(int threads, int ranks, const std::string& started, const std::string& ended);
// Writes DIR/provenance.json atomically.
void write_provenance(const std::string& dir, int threads, int ranks, const std::string& started,
                      const std::string& ended);

}  // namespace decant
