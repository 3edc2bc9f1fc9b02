// The `rhp` command line (CLI11 from Debian): one subcommand per job, each
// with --help, checked values and clear errors.
#include <CLI/CLI.hpp>

#include "game/app/commands.h"

namespace rhp::app {

namespace {

// Every subcommand's options, alive for the whole parse-and-run.
struct AllOptions {
  DemoOptions demo;
  RuntimeBenchOptions runtime;
  PaletteBenchOptions palette;
  PacksBenchOptions packs;
  SimBenchOptions sim;
  RenderOptions render_bench;
  PackCheckOptions pack_check;
  RenderOptions render;
  PlayOptions play;
  NetOptions server;
  NetOptions host;
  NetOptions join;
  ReplayOptions replay;
  NetBenchOptions net_bench;
  SymbolizeOptions symbolize;
  CaptureBenchOptions capture_bench;
  BandwidthBenchOptions bandwidth_bench;
  CaptureSimOptions capture_sim;
  CalibrateOptions calibrate;
};

void add_demo(CLI::App& app, int& code, AllOptions& all) {
  DemoOptions* o = &all.demo;
  auto* c = app.add_subcommand("demo", "headless demo of the avatar runtime: planned actions and motions");
  c->add_option("--avatars", o->avatars, "avatars in the circle")->check(CLI::Range(2, 8));
  c->add_option("--seconds", o->seconds, "length of the scripted session")->check(CLI::Range(1, 3600));
  c->add_option("--seed", o->seed, "seed of the planners");
  c->add_option("--behavior", o->behavior_path, "behavior model file")->check(CLI::ExistingFile);
  c->add_option("--motion", o->motion_path, "motion model file")->check(CLI::ExistingFile);
  c->callback([o, &code] { code = run_demo(*o); });
}

void add_bench(CLI::App& app, int& code, AllOptions& all) {
  auto* bench = app.add_subcommand("bench", "benchmarks (Google Benchmark)");
  bench->require_subcommand(1);

  RuntimeBenchOptions* r = &all.runtime;
  auto* rt =
      bench->add_subcommand("runtime", "cost of one avatar-frame of the runtime and allocations per frame");
  rt->add_option("--avatars", r->avatars, "avatars")->check(CLI::Range(1, 1000000));
  rt->add_flag("--json", r->json, "one JSON line");
  rt->add_option("--min-time", r->min_time_s, "seconds to run at least")->check(CLI::PositiveNumber);
  rt->add_option("--l2m", r->l2m, "local-to-model: incremental or full")
      ->check(CLI::IsMember({"incremental", "full"}));
  rt->add_option("--load", r->load, "typical or busy")->check(CLI::IsMember({"typical", "busy"}));
  rt->add_option("--behavior", r->behavior_path, "behavior model file");
  rt->add_option("--motion", r->motion_path, "motion model file");
  rt->callback([r, &code] { code = run_runtime_bench(*r); });

  PaletteBenchOptions* p = &all.palette;
  auto* pa = bench->add_subcommand("palette", "retarget + skinning palettes per frame for a room of avatars");
  pa->add_option("--avatars", p->avatars, "avatars")->check(CLI::Range(1, 100000));
  pa->add_option("--packs", p->packs, "packs cycled over the avatars")->delimiter(',');
  pa->add_flag("--json", p->json, "one JSON line");
  pa->add_option("--min-time", p->min_time_s, "seconds to run at least")->check(CLI::PositiveNumber);
  pa->callback([p, &code] { code = run_palette_bench(*p); });

  PacksBenchOptions* k = &all.packs;
  auto* pk = bench->add_subcommand("packs", "load time and heap of each bundled avatar pack");
  pk->add_flag("--json", k->json, "one JSON line per pack");
  pk->callback([k, &code] { code = run_packs_bench(*k); });

  SimBenchOptions* m = &all.sim;
  auto* sm =
      bench->add_subcommand("sim", "sim tick cost, the Lua rules' share, and fast-forward replay time");
  sm->add_option("--scenario", m->scenario, "free_play, pointing or lesson:<name>");
  sm->add_option("--participants", m->participants, "participants (bots)")->check(CLI::Range(1, 64));
  sm->add_option("--seconds", m->seconds, "seconds of game to record and replay (3600: one hour)")
      ->check(CLI::Range(1, 36000));
  sm->add_option("--runs", m->runs, "replays to take the median of")->check(CLI::Range(1, 100));
  sm->add_option("--seed", m->seed, "seed of the room");
  sm->add_flag("--json", m->json, "one JSON line");
  sm->callback([m, &code] { code = run_sim_bench(*m); });

  RenderOptions* d = &all.render_bench;
  d->ticks = 0.0;
  auto* rd = bench->add_subcommand("render", "frames per second offscreen (draw + glFinish)");
  rd->add_option("--scene", d->scene, "stage or classroom")->check(CLI::IsMember({"stage", "classroom"}));
  rd->add_option("--avatars", d->packs, "packs cycled over the avatars")->delimiter(',');
  rd->add_option("--count", d->count, "avatars")->check(CLI::Range(1, 64));
  rd->add_option("--action", d->action, "the action every avatar acts");
  rd->add_option("--size", d->size, "WxH");
  rd->add_option("--view", d->view, "overview or participant:N");
  rd->add_flag("--json", d->json, "one JSON line");
  rd->add_option("--min-time", d->min_time_s, "seconds to run at least")->check(CLI::PositiveNumber);
  rd->callback([d, &code] { code = run_render_bench(*d); });

  NetBenchOptions* n = &all.net_bench;
  auto* nb = bench->add_subcommand(
      "net",
      "a real game over ENet in one process: bytes per participant, command delay, host CPU, late join");
  nb->add_option("--scenario", n->scenario, "free_play, pointing or lesson:<name>");
  nb->add_option("--participants", n->participants, "participants, one site each (bots)")
      ->check(CLI::Range(1, 64));
  nb->add_option("--seconds", n->seconds, "seconds measured with the bots acting")->check(CLI::Range(1, 600));
  nb->add_option("--idle-seconds", n->idle_seconds, "then seconds with the bots silent (default: --seconds)")
      ->check(CLI::Range(0, 600));
  nb->add_option("--rtt-ms", n->rtt_ms, "round trip added by a UDP proxy per site")
      ->check(CLI::Range(0, 2000));
  nb->add_option("--jitter-ms", n->jitter_ms, "jitter added each way")->check(CLI::Range(0, 1000));
  nb->add_option("--late-join-after-seconds", n->late_join_after_seconds,
                 "measure a real late join this far into a game")
      ->check(CLI::Range(1, 36000));
  nb->add_option("--seed", n->seed, "seed of the room");
  nb->add_flag("--json", n->json, "one JSON line per measurement");
  nb->callback([n, &code] { code = run_net_bench(*n); });

  CaptureBenchOptions* cb = &all.capture_bench;
  auto* cap = bench->add_subcommand(
      "capture",
      "camera rig frames per second on one core (1 and 2 cameras) and joint error on the closed loop");
  cap->add_option("--frames", cb->frames, "frames of the closed loop rendered and timed (default: all)")
      ->check(CLI::Range(10, 5000));
  cap->add_option("--min-time", cb->min_time_s, "seconds per measurement");
  cap->add_flag("--json", cb->json, "one JSON object");
  cap->callback([cb, &code] { code = run_capture_bench(*cb); });

  BandwidthBenchOptions* bw = &all.bandwidth_bench;
  auto* band = bench->add_subcommand(
      "bandwidth", "bytes per second of the symbol stream against raw motion capture for the same session");
  band->add_option("file", bw->bvh, "a BVH session (default: the scripted performer)")
      ->check(CLI::ExistingFile);
  band->add_option("--situation", bw->situation, "the transfer rules' situation in force");
  band->add_option("--capture-hz", bw->capture_hz, "the raw stream's rate (default: the source's)");
  band->add_flag("--json", bw->json, "one JSON object");
  band->callback([bw, &code] { code = run_bandwidth_bench(*bw); });
}

void add_pack(CLI::App& app, int& code, AllOptions& all) {
  auto* pack = app.add_subcommand("pack", "avatar packs");
  pack->require_subcommand(1);
  PackCheckOptions* o = &all.pack_check;
  auto* check = pack->add_subcommand(
      "check",
      "validate a pack folder (every problem with its place) or a bare .glb/.vrm/.gltf (its bone mapping)");
  check->add_option("path", o->path, "pack folder or figure file")->required()->check(CLI::ExistingPath);
  check->callback([o, &code] { code = run_pack_check(*o); });
}

void add_render(CLI::App& app, int& code, AllOptions& all) {
  RenderOptions* o = &all.render;
  auto* c =
      app.add_subcommand("render", "draw a scene to a PNG (offscreen) or a window; headless: xvfb-run -a");
  c->add_option("--scene", o->scene, "stage or classroom")->check(CLI::IsMember({"stage", "classroom"}));
  c->add_option("--avatars", o->packs, "packs cycled over the avatars, e.g. human,robot,fish")
      ->delimiter(',');
  c->add_option("--count", o->count, "avatars (default: one per pack named)")->check(CLI::Range(1, 64));
  c->add_option("--action,--pose", o->action,
                "neutral, pointing, hands_up, head_turn, ... (aimed at the next one)");
  c->add_option("--ticks", o->ticks, "how far into the action, in sim ticks")->check(CLI::NonNegativeNumber);
  c->add_option("--view", o->view, "overview or participant:N");
  c->add_option("--size", o->size, "WxH, e.g. 1280x720");
  c->add_option("--show-as", o->show_as, "show everyone as this pack, as a site may");
  c->add_option("--screen-text", o->screen_text, "text on the classroom board");
  c->add_option("--mouth", o->mouth_open, "how open every avatar's mouth is, 0..1 (as if speaking)")
      ->check(CLI::Range(0.0, 1.0));
  c->add_option("--bubble", o->bubble, "words in a speech bubble above every avatar");
  auto* shot = c->add_option("--screenshot", o->screenshot, "write the frame to this PNG");
  auto* win = c->add_flag("--window", o->window, "show a window instead");
  shot->excludes(win);
  c->callback([o, &code] { code = run_render(*o); });
}

void add_play(CLI::App& app, int& code, AllOptions& all) {
  PlayOptions* o = &all.play;
  auto* c =
      app.add_subcommand("play", "play a local game: you and bots (headless: bots only, with a transcript)");
  c->add_flag("--headless", o->headless, "no window: bots play every seat and the transcript is printed");
  c->add_option("--scenario", o->scenario,
                "pointing, free_play, or lesson:<name> (scripts/lessons/<name>.lua)");
  c->add_option("--players", o->players, "seats in the game")->check(CLI::Range(1, 64));
  c->add_option("--bots", o->bots, "how many seats bots take (default: all but yours)")
      ->check(CLI::Range(0, 64));
  c->add_option("--seed", o->seed, "seed of the room (same seed, same game)");
  c->add_option("--bot-errors", o->bot_error_per_mille, "bot mistakes per 1000 prompts")
      ->check(CLI::Range(0, 1000));
  c->add_option("--bot-reaction", o->bot_reaction_ticks, "bot reaction time in ticks (30 per second)")
      ->check(CLI::Range(0, 600));
  c->add_option("--max-seconds", o->max_seconds, "stop the game after this long")
      ->check(CLI::Range(1, 36000));
  c->add_option("--avatars", o->packs, "packs the participants declare, cycled")->delimiter(',');
  c->add_option("--show-as", o->show_as, "show everyone as this pack at this site");
  c->add_flag("--checksums", o->checksums, "print the sim checksum every second");
  c->add_option("--screenshot", o->screenshot, "with a window: write the last frame to this PNG");
  c->add_option("--record", o->record, "write the game's replay file here (rhp replay FILE)");
  c->add_option("--input", o->inputs,
                "your body as input, tried in order: camera:SRC[+SRC]@cameras.yaml, vmc:PORT, bvh:FILE");
  c->add_option("--situation", o->situation, "the transfer rules' situation your body input is sent under");
  c->callback([o, &code] { code = run_play(*o); });
}

// The game a host offers: the same options `rhp play` takes.
void add_game_options(CLI::App* c, PlayOptions* o) {
  c->add_option("--scenario", o->scenario, "pointing, free_play, or lesson:<name>");
  c->add_option("--players", o->players, "seats in the game; it starts when all are taken")
      ->check(CLI::Range(1, 64));
  c->add_option("--seed", o->seed, "seed of the room (same seed, same game)");
  c->add_option("--max-seconds", o->max_seconds, "stop the game after this long")
      ->check(CLI::Range(1, 36000));
  c->add_option("--avatars", o->packs, "packs the participants declare, cycled")->delimiter(',');
}

void add_site_options(CLI::App* c, NetOptions* o) {
  c->add_flag("--bot", o->bot, "a bot plays this site's seat(s)");
  c->add_option("--bot-errors", o->play.bot_error_per_mille, "bot mistakes per 1000 prompts")
      ->check(CLI::Range(0, 1000));
  c->add_option("--bot-reaction", o->play.bot_reaction_ticks, "bot reaction time in ticks")
      ->check(CLI::Range(0, 600));
  c->add_option("--seat", o->seats, "the seat(s) to play (default: any free one)")->check(CLI::Range(0, 63));
  c->add_option("--name", o->name, "how this site is named in the host's log");
  c->add_flag("--checksums", o->play.checksums, "print the sim checksum every second");
  c->add_option("--record", o->play.record, "write the game's replay file here (rhp replay FILE)");
  c->add_option("--inject-desync-at", o->inject_desync_at,
                "test hook: this site's sim diverges at this tick");
  c->add_flag("--headless", o->play.headless, "no window even with a display: print the transcript");
  c->add_option("--show-as", o->play.show_as, "with a window: show everyone as this pack at this site");
  c->add_option("--screenshot", o->play.screenshot, "with a window: write the last frame to this PNG");
  c->add_option(
      "--input", o->play.inputs,
      "with a window: your body as input, tried in order: camera:SRC[+SRC]@cameras.yaml, vmc:PORT, bvh:FILE");
  c->add_option("--situation", o->play.situation,
                "the transfer rules' situation your body input is sent under");
  c->add_option("--voice", o->voice.mode, "voice: open-mic (default), push-to-talk (hold V) or off")
      ->check(CLI::IsMember({"open-mic", "push-to-talk", "off"}));
  c->add_option(
      "--voice-input", o->voice.input,
      "what you say: device (the microphone), none, or a 16 kHz mono WAV file spoken from the start");
  c->add_option("--voice-output", o->voice.output,
                "what you hear: device (the speakers), none, or a WAV file written at the end");
  c->add_option("--bot-voice", o->voice.bot_voice,
                "bots speak their words from DIR/<word>.wav, by voice alone (the words are spotted)");
  c->add_option("--mute", o->voice.mute, "seat(s) whose voice is not played here")->check(CLI::Range(0, 63));
  c->add_flag("--listen", o->voice.listen, "also spot words in what is heard, and report them at the end");
}

void add_net_common(CLI::App* c, NetOptions* o) {
  c->add_option("--room", o->room, "the room code: every site types the same; nobody else gets in")
      ->required();
  c->add_flag("--stats", o->stats, "network statistics on stderr (RTT, delay, bandwidth, drops)");
  c->add_option("--desync-dir", o->dump_dir, "where diverged states are written for diffing");
}

void add_net(CLI::App& app, int& code, AllOptions& all) {
  NetOptions* s = &all.server;
  auto* server = app.add_subcommand("server", "host a game across sites, headless; exits when the game ends");
  server->add_option("--port", s->port, "UDP port to listen on");
  add_game_options(server, &s->play);
  add_net_common(server, s);
  server->callback([s, &code] { code = run_server(*s); });

  NetOptions* h = &all.host;
  auto* host = app.add_subcommand("host", "host a game across sites and play a seat of it");
  host->add_option("--port", h->port, "UDP port to listen on");
  add_game_options(host, &h->play);
  add_net_common(host, h);
  add_site_options(host, h);
  host->callback([h, &code] { code = run_host(*h); });

  NetOptions* j = &all.join;
  auto* join = app.add_subcommand("join", "join a game across sites; prints the game's transcript");
  join->add_option("address", j->address, "the host, HOST:PORT")->required();
  add_net_common(join, j);
  add_site_options(join, j);
  join->add_option("--retry-seconds", j->retry_seconds, "keep asking for a taken seat this long")
      ->check(CLI::Range(0, 3600));
  join->callback([j, &code] { code = run_join(*j); });

  ReplayOptions* r = &all.replay;
  auto* replay = app.add_subcommand("replay", "play a recorded game again, bit for bit");
  replay->add_option("file", r->path, "the replay file (--record)")->required()->check(CLI::ExistingFile);
  replay->add_flag("--headless", r->headless, "print the transcript only");
  replay->add_option("--voice-output", r->voice_output,
                     "write the recorded voices to this WAV, each where its tick is in the game");
  replay->add_option("--view", r->view, "draw the game from this participant's seat");
  replay->add_flag("--checksums", r->checksums, "print the sim checksum every second");
  replay->add_option("--screenshot", r->screenshot, "with a window: write the last frame here");
  replay->callback([r, &code] { code = run_replay(*r); });
}

void add_acquire(CLI::App& app, int& code, AllOptions& all) {
  SymbolizeOptions* o = &all.symbolize;
  auto* c = app.add_subcommand("symbolize",
                               "recognise symbols from a BVH file, cameras, video files or a VMC stream");
  c->add_option("file", o->bvh, "a BVH motion file")->check(CLI::ExistingFile);
  c->add_option("--camera", o->cameras,
                "a camera (0, /dev/video0) or video file; once per calibrated camera");
  c->add_option("--calibration", o->calibration, "the rig's cameras.yaml (rhp calibrate)");
  c->add_option("--vmc", o->vmc_port, "receive the VMC protocol (OSC) on this UDP port")
      ->check(CLI::Range(1, 65535));
  c->add_option("--bind", o->bind, "the VMC listener's address");
  c->add_flag("--scripted", o->scripted, "the closed loop's scripted performer (no cameras)");
  c->add_option("--participants", o->participants, "the room: others on a row in front")
      ->check(CLI::Range(2, 9));
  c->add_option("--situation", o->situation, "the transfer rules' situation in force, or all");
  c->add_option("--rules", o->rules, "a transfer rules file");
  c->add_flag("--no-early", o->no_early, "point only when the arm is fully extended");
  c->add_option("--unit-scale", o->unit_scale, "BVH: metres per file unit (default: inferred)");
  c->add_option("--seconds", o->seconds, "live sources: stop after this long")->check(CLI::Range(0, 86400));
  c->add_option("--audio", o->audio, "a 16 kHz mono WAV file: spoken words as say symbols");
  c->add_option("--scenario", o->scenario, "--audio: the words of pointing, free_play or lesson:<name>");
  c->add_option("--names", o->names, "--audio: names a lesson's {X} may be (default: the lesson cast)");
  c->add_flag("--json", o->json, "one JSON object per symbol edge");
  c->callback([o, &code] { code = run_symbolize(*o); });

  CalibrateOptions* k = &all.calibrate;
  auto* cal = app.add_subcommand("calibrate",
                                 "calibrate a camera from board images (or --synthetic N) into a rig file");
  cal->add_option("--board", k->board, "chessboard or charuco")
      ->check(CLI::IsMember({"chessboard", "charuco"}));
  cal->add_option("--squares", k->squares, "squares along x and y, WxH (9x6)");
  cal->add_option("--square-mm", k->square_mm, "printed square side")->check(CLI::PositiveNumber);
  cal->add_option("--marker-mm", k->marker_mm, "charuco marker side")->check(CLI::PositiveNumber);
  cal->add_option("--dictionary", k->dictionary, "charuco: OpenCV predefined dictionary (0: DICT_4X4_50)")
      ->check(CLI::Range(0, 20));
  cal->add_option("--images", k->images, "a directory or a glob of board images");
  cal->add_option("--world-pose-image", k->world_pose_image, "the board on the floor at the world origin")
      ->check(CLI::ExistingFile);
  cal->add_option("--name", k->name, "camera name in the rig file");
  cal->add_option("--synthetic", k->synthetic, "calibrate N rendered views of a virtual camera")
      ->check(CLI::Range(0, 200));
  cal->add_option("--seed", k->seed, "synthetic noise seed");
  cal->add_option("--write-images", k->write_images, "synthetic: also write the views as PNGs here");
  cal->add_option("--out", k->out, "rig file to write");
  cal->callback([k, &code] { code = run_calibrate(*k); });

  CaptureSimOptions* m = &all.capture_sim;
  auto* sim = app.add_subcommand(
      "capture-sim",
      "render the scripted performer from virtual cameras to video files and their calibration");
  sim->add_option("--out", m->out_dir,
                  "folder for camera<N>.avi, cameras.yaml, performance.bvh and script.jsonl")
      ->required();
  sim->add_option("--cameras", m->cameras, "virtual cameras")->check(CLI::Range(1, 3));
  sim->add_option("--fps", m->fps, "frames per second")->check(CLI::Range(5.0, 60.0));
  sim->add_flag("--bvh-only", m->bvh_only, "only the performance as BVH and the script (no rendering)");
  sim->callback([m, &code] { code = run_capture_sim(*m); });
}

}  // namespace

int run_cli(int argc, char** argv) {
  CLI::App app{"rhp — Real-time Human Proxy: meet, play and learn through avatars", "rhp"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "help for every command");
  int code = 0;
  AllOptions all;
  add_play(app, code, all);
  add_net(app, code, all);
  add_render(app, code, all);
  add_pack(app, code, all);
  add_bench(app, code, all);
  add_demo(app, code, all);
  add_acquire(app, code, all);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return code;
}

}  // namespace rhp::app
