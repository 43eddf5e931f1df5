// `lineloc synth`: a rendered synthetic sequence (docs/synth.md): images of a procedural indoor
// scene along a smooth flight, EuRoC layout, ground truth, VIO prior, true edges, LiDAR scan.
#include "lineloc/app/command.h"
#include "lineloc/app/dataset_bag.h"
#include "lineloc/app/option_flags.h"
#include "lineloc/app/synth_sequence.h"
#include "lineloc/core/output.h"

#include "assets_dir.h"
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

namespace lineloc::app {
namespace {

struct SynthArgs {
  std::string out;
  std::string bag_out;  // also write the sequence as a ROS 1 bag
  SynthOptions options;
  bool sample = false;
};

// --sample: the bundled sample's folder (generated first when it is not cached), on stdout.
int RunSample() {
  RenderedSample sample;
  const core::Status status = EnsureRenderedSample(AssetsDir() / "sample" / "synth.yaml", &sample);
  if (!status.ok()) return ReportError(status);
  if (sample.generated) std::fprintf(stderr, "rendered the sample in %.1f s\n", sample.seconds);
  std::printf("%s\n", sample.dataset.string().c_str());
  return kExitOk;
}

int RunSynth(const SynthArgs& args) {
  if (args.sample) return RunSample();
  if (args.out.empty()) return ReportError("lineloc synth: --out DIR is required (or --sample)");
  std::string error;
  if (!args.options.IsValid(&error)) return ReportError("lineloc synth: " + error);
  SynthSummary summary;
  // Built beside --out and renamed into place (an earlier synth output is replaced whole).
  const core::Status written =
      core::ReplaceFolder(args.out, "synth.yaml", [&](const std::filesystem::path& tmp) {
        return WriteSynthSequence(tmp, args.options, &summary);
      });
  if (!written.ok()) return ReportError(written);
  std::printf("wrote %s: scene %s, seed %d, %d frames (752x480, %.0f Hz), path %.1f m\n",
              args.out.c_str(), args.options.scene.c_str(), args.options.seed, summary.frames,
              args.options.rate_hz, summary.path_length_m);
  std::printf("true edges: %d; scan: %zu points; prior ATE %.3f m (unaligned)\n",
              summary.true_edges, summary.scan_points, summary.prior_ate_m);
  std::printf("time: render %.1f s (%.1f ms/frame), png wait %.1f s, scan %.1f s, total %.1f s\n",
              summary.render_s, 1e3 * summary.render_s / std::max(summary.frames, 1),
              summary.write_s, summary.scan_s, summary.total_s);
  if (!args.bag_out.empty()) {
    const DatasetBagTopics topics;
    if (const core::Status s = WriteDatasetBag(args.out, args.bag_out, topics); !s.ok()) {
      return ReportError("--bag-out: " + s.message());
    }
    std::printf("wrote %s (%s mono8, %s nav_msgs/Odometry of prior.tum)\n", args.bag_out.c_str(),
                topics.image.c_str(), topics.prior.c_str());
  }
  return kExitOk;
}

std::function<int()> SetupSynth(CLI::App* sub) {
  auto args = std::make_shared<SynthArgs>();
  sub->add_option("--out", args->out, "output folder (EuRoC ASL layout plus lineloc files)");
  sub->add_option("--bag-out", args->bag_out,
                  "also write the images and the VIO prior as a ROS 1 bag (replay it with --bag)");
  sub->add_flag("--sample", args->sample,
                "print the bundled sample's folder, rendering it first from "
                "assets/sample/synth.yaml when it is not cached");
  FlagAdder flags(sub);
  args->options.VisitFields(&flags);
  return [args] { return RunSynth(*args); };
}

const bool kRegistered = RegisterCommand(
    {"synth", "a rendered synthetic sequence (images, LiDAR scan, ground truth, VIO prior)", 80,
     &SetupSynth});

}  // namespace
}  // namespace lineloc::app
