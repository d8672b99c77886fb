// fuzz/make_seeds.cpp — the seed corpus: every bundled profile (profiles/*.csv, given as the
// first argument), decimated to about 60 points, written in every format with the project's
// writers into <out>/<target>/ (the second argument), one file per profile and format.
// Usage: make_seeds PROFILE_DIR OUT_DIR
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "wheelset/io/any.hpp"
#include "wheelset/io/write.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_seeds PROFILE_DIR OUT_DIR\n");
    return 2;
  }
  namespace fs = std::filesystem;
  using namespace wheelset;
  const fs::path in_dir(argv[1]), out_dir(argv[2]);
  int written = 0;
  for (const auto& entry : fs::directory_iterator(in_dir)) {
    if (entry.path().extension() != ".csv") continue;
    const ProfilePoints all = read_profile_csv(entry.path());
    const bool rail = entry.path().stem().string().find("Rail") != std::string::npos ||
                      entry.path().stem().string().find("UIC") != std::string::npos;
    const ProfileKind kind = rail ? ProfileKind::kRail : ProfileKind::kWheel;
    ProfilePoints p;
    p.source = entry.path().stem().string();
    const std::size_t step = std::max<std::size_t>(1, all.size() / 60);
    for (std::size_t i = 0; i < all.size(); i += step) {
      p.lateral.push_back(all.lateral[i]);
      p.vertical.push_back(all.vertical[i]);
    }
    const std::pair<ProfileFormat, const char*> formats[] = {{ProfileFormat::kCsv, "csv"},
                                                             {ProfileFormat::kSimpack, "simpack"},
                                                             {ProfileFormat::kMiniprof, "miniprof"},
                                                             {ProfileFormat::kGensys, "gensys"},
                                                             {ProfileFormat::kVampire, "vampire"}};
    for (const auto& [format, target] : formats) {
      const std::string text = format_profile(p, kind, format, {"seed from " + p.source});
      for (const std::string& dir : {std::string(target), std::string("any")}) {
        fs::create_directories(out_dir / dir);
        std::ofstream out(out_dir / dir / (p.source + "." + target), std::ios::binary);
        // fuzz_any reads its options from the first byte: 0 = no kind given, default name.
        if (dir == "any") out << static_cast<char>(kind == ProfileKind::kRail ? 3 : 1);
        out << text;
        ++written;
      }
    }
  }
  std::printf("make_seeds: %d seed files in %s\n", written, out_dir.string().c_str());
  return written > 0 ? 0 : 1;
}
