// game::app — the subcommands of `rhp`, each behind a plain options struct
// that cli.cpp fills from the command line (CLI11). Each run_* returns the
// process exit code: 0 success, 1 a run-time failure (message printed), 2 a
// usage error.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rhp::app {

// Where the default assets are: $RHP_ASSETS, else the source tree's assets/.
std::string asset_dir();

// Parses argv and runs the chosen subcommand.
int run_cli(int argc, char** argv);

struct DemoOptions {
  int avatars = 3;
  int seconds = 20;
  std::uint64_t seed = 1;
  std::string behavior_path;  // empty: the asset folder's default
  std::string motion_path;
};
int run_demo(const DemoOptions& o);

struct RuntimeBenchOptions {
  int avatars = 1000;
  bool json = false;
  double min_time_s = 2.0;
  std::string l2m = "incremental";  // or "full"
  std::string load = "typical";     // or "busy"
  std::string behavior_path;
  std::string motion_path;
};
int run_runtime_bench(const RuntimeBenchOptions& o);

struct PaletteBenchOptions {
  int avatars = 40;
  std::vector<std::string> packs = {"human", "robot", "fish"};
  bool json = false;
  double min_time_s = 1.0;
};
int run_palette_bench(const PaletteBenchOptions& o);

struct PacksBenchOptions {
  bool json = false;
};
int run_packs_bench(const PacksBenchOptions& o);

struct SimBenchOptions {
  std::string scenario = "free_play";
  int participants = 4;
  int seconds = 60;  // of game recorded, then replayed
  int runs = 3;
  std::uint64_t seed = 1;
  bool json = false;
};
int run_sim_bench(const SimBenchOptions& o);

struct PackCheckOptions {
  std::string path;
};
int run_pack_check(const PackCheckOptions& o);

struct RenderOptions {
  std::string scene = "stage";  // or "classroom"
  std::vector<std::string> packs = {"human", "robot", "fish"};
  int count = 0;  // 0: one per pack named
  std::string action;
  double ticks = 30.0;
  std::string view = "overview";  // or participant:N
  std::string size = "1280x720";
  std::string show_as;
  std::string screen_text;
  float mouth_open = 0.0f;  // every avatar's mouth, 0..1
  std::string bubble;       // every avatar's speech bubble ("": none)
  std::string screenshot;
  bool window = false;
  // bench render only
  bool json = false;
  double min_time_s = 2.0;
};
int run_render(const RenderOptions& o);
int run_render_bench(const RenderOptions& o);

struct PlayOptions {
  bool headless = false;
  std::string scenario = "pointing";  // or lesson:<name>
  int players = 4;                    // seats in the game
  int bots = -1;                      // how many of them are bots; -1: all but the user's (all when headless)
  std::uint64_t seed = 1;
  int bot_error_per_mille = 100;
  int bot_reaction_ticks = 24;
  int max_seconds = 600;
  std::vector<std::string> packs = {"human", "robot", "fish"};
  std::string show_as;
  bool checksums = false;  // print the sim checksum every second
  std::string screenshot;  // with a window: write the last frame here
  std::string record;      // write the game's replay file here ("": none)
  // The person's body as input, in order of preference (body_input.h): a
  // camera rig, a VMC stream, a BVH file; keyboard and gamepad always work too.
  // Headless, a chain makes seat 0 the person's instead of a bot's.
  std::vector<std::string> inputs;
  std::string situation = "standing";  // the transfer rules' situation the inputs send under
};
int run_play(const PlayOptions& o);

// A site's voice (site_voice.h).
struct VoiceOptions {
  std::string mode = "open-mic";  // open-mic, push-to-talk, off
  std::string input = "device";   // device, none, or a WAV file spoken from the start of the game
  std::string output = "device";  // device, none, or a WAV file of what this site hears
  std::string bot_voice;          // DIR: bots speak their words from DIR/<word>.wav, and only by voice
  std::vector<int> mute;          // seats not played here
  bool listen = false;            // also spot words in what is heard (the voice tests and figures)
};

// `rhp server`, `rhp host`, `rhp join`: a game across sites (net_command.cpp).
struct NetOptions {
  PlayOptions play;                     // the game (server, host) and this site's bots
  std::uint16_t port = 7777;            // server, host: where to listen
  std::string address;                  // join: HOST:PORT
  std::string room;                     // the room code every site types
  std::vector<int> seats;               // join, host: the seats asked for (empty: any one)
  bool bot = false;                     // a bot plays this site's seats
  bool stats = false;                   // network statistics on stderr, once a second and at the end
  std::string dump_dir = "rhp-desync";  // desync state dumps
  std::string name;                     // how this site is named in the host's log
  int retry_seconds = 30;               // join: keep asking for a taken seat this long (a restart)
  int inject_desync_at = -1;            // test hook: diverge this site's sim at this tick
  VoiceOptions voice;                   // join, host: this site's voice
};
int run_server(const NetOptions& o);
int run_host(const NetOptions& o);
int run_join(const NetOptions& o);

struct ReplayOptions {
  std::string path;
  bool headless = false;
  int view = -1;  // the participant whose view is drawn (-1: the overview)
  bool checksums = false;
  std::string screenshot;
  std::string voice_output;  // the recorded voices, each at the tick it was spoken on, to this WAV
};
int run_replay(const ReplayOptions& o);

// `rhp bench net` (net_bench_command.cpp): a real game over ENet in one process.
struct NetBenchOptions {
  std::string scenario = "free_play";
  int participants = 4;             // one site each, bots in every seat
  int seconds = 10;                 // measured with the bots acting
  int idle_seconds = -1;            // then measured with them silent (-1: as long as --seconds; 0: none)
  int rtt_ms = 0;                   // > 0: each site through a UdpConditioner, RTT/2 each way
  int jitter_ms = 0;                // added per direction, uniform in [0, J]
  int late_join_after_seconds = 0;  // > 0: measure a real late join this far into a game instead
  std::uint64_t seed = 1;
  bool json = false;
};
int run_net_bench(const NetBenchOptions& o);

// `rhp symbolize` (symbolize_command.cpp): body frames → the symbols a site sends.
struct SymbolizeOptions {
  std::string bvh;                   // a BVH file
  std::vector<std::string> cameras;  // devices ("0", "/dev/video0") or video files, one per calibrated camera
  std::string calibration;           // cameras.yaml from rhp calibrate
  int vmc_port = 0;                  // > 0: a VMC (OSC) stream on this UDP port
  std::string bind = "127.0.0.1";    // the VMC listener's address
  bool scripted = false;             // the closed loop's scripted performer, without cameras
  int participants = 5;              // the room: the others on a row in front (front_row_view)
  std::string situation = "standing";  // of the transfer rules; "all": no filtering
  std::string rules;                   // transfer rules file ("": the assets' default)
  bool no_early = false;               // pointing only when the arm is fully extended
  double unit_scale = 0.0;             // BVH metres per unit (0: infer)
  int seconds = 0;                     // live sources: stop after this long (0: until the source ends)
  std::string audio;                   // a 16 kHz mono WAV: spoken words → say(token)
  std::string scenario = "pointing";   // --audio: whose words (pointing, free_play, lesson:<name>)
  std::vector<std::string> names;  // --audio: who "{B}" in a lesson line may be (default: the lesson cast)
  bool json = false;
};
int run_symbolize(const SymbolizeOptions& o);

// `rhp capture-sim` (capture_bench_command.cpp): the closed loop written out
// as video files, their calibration and the ground truth, for `rhp symbolize --camera`.
struct CaptureSimOptions {
  std::string out_dir;
  int cameras = 2;
  double fps = 30.0;
  bool bvh_only = false;  // only performance.bvh and script.jsonl (no GL)
};
int run_capture_sim(const CaptureSimOptions& o);

// `rhp bench capture`: the rig's cost per frame on one core and its accuracy.
struct CaptureBenchOptions {
  int frames = 0;  // 0: the whole scripted performance
  double min_time_s = 1.0;
  bool json = false;
};
int run_capture_bench(const CaptureBenchOptions& o);

// `rhp bench bandwidth`: symbol stream against raw capture for one session.
struct BandwidthBenchOptions {
  std::string bvh;  // "": the scripted performer
  std::string situation = "standing";
  double capture_hz = 0.0;  // 0: the source's own rate
  bool json = false;
};
int run_bandwidth_bench(const BandwidthBenchOptions& o);

// `rhp calibrate` (calibrate_command.cpp): one camera's intrinsics from views
// of a printed board, optionally its place in the rig from one view of the board
// lying at the world origin, written to a rig file (rhp/acquire/camera_model.h).
struct CalibrateOptions {
  std::string board = "chessboard";  // or "charuco"
  std::string squares = "9x6";       // SQUARES along x and y (a 9x6 chessboard has 8x5 inner corners)
  double square_mm = 30.0;
  double marker_mm = 22.0;       // charuco: the marker's side
  int dictionary = 0;            // charuco: OpenCV's predefined dictionary number (0: DICT_4X4_50)
  std::string images;            // a directory (every .png/.jpg/.jpeg/.bmp/.tif in it) or a glob pattern
  std::string world_pose_image;  // optional: the board on the floor at the world origin (see the .cpp)
  std::string name = "cam0";     // the camera's name in the rig file
  int synthetic = 0;             // > 0: calibrate N rendered views of a virtual camera instead of images
  std::uint64_t seed = 1;        // synthetic: pixel noise seed
  std::string write_images;      // synthetic: also write the views here as PNGs (for trying --images)
  std::string out = "cameras.yaml";
};
int run_calibrate(const CalibrateOptions& o);

}  // namespace rhp::app
