# End-to-end: the `rhp` command as a user runs it, headless.

add_test(NAME e2e.demo_transcript COMMAND rhp demo --avatars 3 --seconds 20)
set_tests_properties(e2e.demo_transcript PROPERTIES
  # The scripted session: P1 walks and points at once (unified motion), and a
  # pointing symbol lands while spontaneous actions run.
  PASS_REGULAR_EXPRESSION "outward pointing\\(P1\\).*"
  FAIL_REGULAR_EXPRESSION "error|RHP_ASSERT")

add_test(NAME e2e.bench_runtime_json COMMAND rhp bench runtime --avatars 20 --min-time 0.05 --json)
set_tests_properties(e2e.bench_runtime_json PROPERTIES
  PASS_REGULAR_EXPRESSION "^\\{\"benchmark\":\"runtime\",\"avatars\":20,\"bones\":55,.*\"ns_per_avatar_frame\":[0-9.]+,\"allocs_per_frame\":0\\.000")

add_test(NAME e2e.unknown_command COMMAND rhp frobnicate)
set_tests_properties(e2e.unknown_command PROPERTIES WILL_FAIL TRUE)

add_test(NAME e2e.bench_bad_model COMMAND rhp bench runtime --avatars 2 --behavior /nonexistent/behavior.json)
set_tests_properties(e2e.bench_bad_model PROPERTIES
  PASS_REGULAR_EXPRESSION "/nonexistent/behavior.json")

# Avatar packs: the bundled ones pass; a bad one lists every problem with its place.
foreach(pack human robot fish)
  add_test(NAME e2e.pack_check_${pack} COMMAND rhp pack check ${PROJECT_SOURCE_DIR}/assets/avatars/${pack})
  set_tests_properties(e2e.pack_check_${pack} PROPERTIES PASS_REGULAR_EXPRESSION "\nok: " FAIL_REGULAR_EXPRESSION "error: ")
endforeach()
add_test(NAME e2e.pack_check_bad COMMAND rhp pack check ${PROJECT_SOURCE_DIR}/tests/data/packs/bad_manifest)
set_tests_properties(e2e.pack_check_bad PROPERTIES
  PASS_REGULAR_EXPRESSION "/name: must be.*/figure: .* may not leave the pack folder.*/bones/hips: must be a string.*/display_colour: must be .*refused: .*\\(4 problems\\)")
add_test(NAME e2e.pack_check_bare_figure COMMAND rhp pack check ${PROJECT_SOURCE_DIR}/assets/avatars/robot/robot.glb)
set_tests_properties(e2e.pack_check_bare_figure PROPERTIES
  PASS_REGULAR_EXPRESSION "humanoid bones from auto: [0-9]+ mapped: hips=mixamorig:Hips.*\nok: ")

add_test(NAME e2e.bench_palette_json COMMAND rhp bench palette --avatars 40 --min-time 0.05 --json)
set_tests_properties(e2e.bench_palette_json PROPERTIES
  PASS_REGULAR_EXPRESSION "^\\{\"benchmark\":\"palette\",\"avatars\":40,\"joints\":[0-9]+,\"frames\":[0-9]+,\"us_per_frame\":[0-9.]+,\"allocs_per_frame\":0\\.000\\}")
add_test(NAME e2e.bench_packs_json COMMAND rhp bench packs --json)
set_tests_properties(e2e.bench_packs_json PROPERTIES
  PASS_REGULAR_EXPRESSION "\"pack\":\"human\".*\"pack\":\"robot\".*\"pack\":\"fish\".*\"heap_bytes\":[1-9]")

# `rhp render` as a user runs it headless: under xvfb-run, one X server at a
# time (the lock the render tests share), and with no display at all.
find_program(RHP_XVFB_RUN xvfb-run REQUIRED DOC "xvfb + xauth (tools/setup installs them)")
find_program(RHP_FLOCK flock REQUIRED)
set(rhp_under_x ${CMAKE_COMMAND} -E env
    "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/game/render/lsan.supp:print_suppressions=0"
    ${RHP_FLOCK} /tmp/rhp-render-xvfb.lock ${RHP_XVFB_RUN} -a -s "-screen 0 1280x720x24 -noreset" $<TARGET_FILE:rhp>)
add_test(NAME e2e.render_classroom_screenshot
         COMMAND ${rhp_under_x} render --scene classroom --avatars human,robot,fish --action hands_up
                 --screen-text "Please play the role of A, Mr. Blue" --screenshot ${CMAKE_CURRENT_BINARY_DIR}/classroom.png)
set_tests_properties(e2e.render_classroom_screenshot PROPERTIES
  PASS_REGULAR_EXPRESSION "classroom, 3 avatars, 1280x720 on llvmpipe.*classroom.png")
add_test(NAME e2e.render_stage_forty_classroom COMMAND ${rhp_under_x} render --scene classroom --count 40
         --avatars human,robot,fish --view participant:1 --size 640x360 --screenshot ${CMAKE_CURRENT_BINARY_DIR}/forty.png)
set_tests_properties(e2e.render_stage_forty_classroom PROPERTIES PASS_REGULAR_EXPRESSION "classroom, 40 avatars")
add_test(NAME e2e.render_missing_pack_falls_back COMMAND ${rhp_under_x} render --avatars human,dragon --size 320x180
         --screenshot ${CMAKE_CURRENT_BINARY_DIR}/fallback.png)
set_tests_properties(e2e.render_missing_pack_falls_back PROPERTIES
  PASS_REGULAR_EXPRESSION "P2: this site has no pack \"dragon\": showing \"human\".*stage, 2 avatars")
# A speaking avatar (issue 7): the fish's and the human's mouths open with
# --mouth, a speech bubble shows with --bubble.
add_test(NAME e2e.render_speech
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render/speech.sh ${rhp_under_x} ${CMAKE_CURRENT_BINARY_DIR}/speech)
set_tests_properties(e2e.render_speech PROPERTIES PASS_REGULAR_EXPRESSION "ok: speech rendered"
                     FAIL_REGULAR_EXPRESSION "FAIL|RHP_ASSERT")
add_test(NAME e2e.render_no_display
         COMMAND ${CMAKE_COMMAND} -E env DISPLAY=:999 $<TARGET_FILE:rhp> render --screenshot ${CMAKE_CURRENT_BINARY_DIR}/none.png)
set_tests_properties(e2e.render_no_display PROPERTIES
  PASS_REGULAR_EXPRESSION "render: cannot create an OpenGL 3.3 context: .*")
add_test(NAME e2e.bench_render_json COMMAND ${rhp_under_x} bench render --scene stage --count 4 --size 320x180
         --min-time 0.2 --json)
set_tests_properties(e2e.bench_render_json PROPERTIES
  PASS_REGULAR_EXPRESSION "^\\{\"benchmark\":\"render\",\"scene\":\"stage\",\"avatars\":4,\"width\":320,\"height\":180,\"frames\":[0-9]+,\"fps\":[0-9.]+")

# `rhp play` headless: a whole game with bots to its result; the same seed gives
# the same transcript (compared in two processes by the script).
add_test(NAME e2e.play_pointing_headless COMMAND rhp play --headless --scenario pointing --players 4 --seed 7)
set_tests_properties(e2e.play_pointing_headless PROPERTIES
  PASS_REGULAR_EXPRESSION "tick +0  prompt .*says \"A\".*points at.*\nresult: .*P1: -?[0-9]+; P2: -?[0-9]+; P3: -?[0-9]+; P4: -?[0-9]+\nticks: [0-9]+, checksum: [0-9a-f]+"
  FAIL_REGULAR_EXPRESSION "script_error")
add_test(NAME e2e.play_same_seed_same_transcript
         COMMAND sh -c "a=$($<TARGET_FILE:rhp> play --headless --players 5 --seed 3 --checksums | cksum) && b=$($<TARGET_FILE:rhp> play --headless --players 5 --seed 3 --checksums | cksum) && c=$($<TARGET_FILE:rhp> play --headless --players 5 --seed 4 | cksum) && [ \"$a\" = \"$b\" ] && [ \"$a\" != \"$c\" ] && echo same-seed-same-game")
set_tests_properties(e2e.play_same_seed_same_transcript PROPERTIES PASS_REGULAR_EXPRESSION "same-seed-same-game")
add_test(NAME e2e.play_perfect_bots_finish_all_rounds COMMAND rhp play --headless --players 3 --bot-errors 0)
set_tests_properties(e2e.play_perfect_bots_finish_all_rounds PROPERTIES PASS_REGULAR_EXPRESSION "result: All 6 rounds played")
add_test(NAME e2e.play_bad_arguments COMMAND rhp play --headless --players 2)
set_tests_properties(e2e.play_bad_arguments PROPERTIES PASS_REGULAR_EXPRESSION "pointing is for 3 to 8 participants, not 2")
add_test(NAME e2e.play_unknown_scenario COMMAND rhp play --headless --scenario chess)
set_tests_properties(e2e.play_unknown_scenario PROPERTIES PASS_REGULAR_EXPRESSION "unknown scenario 'chess'")
add_test(NAME e2e.help_lists_commands COMMAND rhp --help)
set_tests_properties(e2e.help_lists_commands PROPERTIES PASS_REGULAR_EXPRESSION "play.*render.*pack.*bench.*demo")
add_test(NAME e2e.bad_option_value COMMAND rhp render --scene moon --screenshot x.png)
set_tests_properties(e2e.bad_option_value PROPERTIES PASS_REGULAR_EXPRESSION "--scene: moon not in \\{stage,classroom\\}" WILL_FAIL FALSE)
add_test(NAME e2e.bench_sim_json COMMAND rhp bench sim --participants 8 --seconds 20 --runs 2 --json)
set_tests_properties(e2e.bench_sim_json PROPERTIES
  PASS_REGULAR_EXPRESSION "^\\{\"benchmark\":\"sim\",\"scenario\":\"free_play\",\"participants\":8,\"ticks\":600,.*\"us_per_tick\":[0-9.]+")
add_test(NAME e2e.play_free_play COMMAND rhp play --headless --scenario free_play --players 12 --max-seconds 20)
set_tests_properties(e2e.play_free_play PROPERTIES PASS_REGULAR_EXPRESSION "score .*\nresult: not finished after 20 s")
foreach(lesson introductions directions)
  add_test(NAME e2e.play_lesson_${lesson} COMMAND rhp play --headless --scenario lesson:${lesson} --seed 3 --bot-errors 0)
  set_tests_properties(e2e.play_lesson_${lesson} PROPERTIES
    PASS_REGULAR_EXPRESSION "Please play the role of A.*\nresult: Lesson ${lesson} finished"
    FAIL_REGULAR_EXPRESSION "script_error")
endforeach()
add_test(NAME e2e.play_unknown_lesson COMMAND rhp play --headless --scenario lesson:nosuch)
set_tests_properties(e2e.play_unknown_lesson PROPERTIES PASS_REGULAR_EXPRESSION "scripts/lessons/nosuch.lua: cannot open")
# `rhp play` in a window (Xvfb): bots in every seat but yours, real-time ticks,
# the HUD, and the last frame as a PNG.
add_test(NAME e2e.play_window COMMAND ${rhp_under_x} play --players 4 --max-seconds 2
         --screenshot ${CMAKE_CURRENT_BINARY_DIR}/play.png)
set_tests_properties(e2e.play_window PROPERTIES
  PASS_REGULAR_EXPRESSION "in a window, 4 participants \\(you are P1, bots play the rest\\).*last frame -> .*play.png.*\nticks: 60,")
# A scenario chooses its situation's transfer rules and behavior model; names
# the site does not have are refused, naming the script and what is known.
add_test(NAME e2e.play_unknown_situation COMMAND ${CMAKE_COMMAND} -E env RHP_SCRIPTS=${PROJECT_SOURCE_DIR}/tests/data/scripts/bad_situation
         $<TARGET_FILE:rhp> play --headless --players 3)
set_tests_properties(e2e.play_unknown_situation PROPERTIES
  PASS_REGULAR_EXPRESSION "transfer_rules \"nowhere\" is not a situation of .*default.json \\(dance_lesson, seated, standing\\)")
add_test(NAME e2e.play_unknown_behavior COMMAND ${CMAKE_COMMAND} -E env RHP_SCRIPTS=${PROJECT_SOURCE_DIR}/tests/data/scripts/bad_behavior
         $<TARGET_FILE:rhp> play --headless --players 3)
set_tests_properties(e2e.play_unknown_behavior PROPERTIES
  PASS_REGULAR_EXPRESSION "pointing_game.lua: its behavior model: .*nosuch.json")

# A local game's replay plays back to the same transcript (after its first line, which names the command).
add_test(NAME e2e.play_record_replay
         COMMAND sh -c "$<TARGET_FILE:rhp> play --headless --players 5 --seed 3 --checksums --record local.rhpreplay | tail -n +2 >play.out && $<TARGET_FILE:rhp> replay local.rhpreplay --headless --checksums | tail -n +2 >replay.out && cmp play.out replay.out && tail -n 1 replay.out"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(e2e.play_record_replay PROPERTIES PASS_REGULAR_EXPRESSION "^ticks: [0-9]+, checksum: [0-9a-f]+")
add_test(NAME e2e.replay_bad_file COMMAND rhp replay ${PROJECT_SOURCE_DIR}/README.md --headless)
set_tests_properties(e2e.replay_bad_file PROPERTIES PASS_REGULAR_EXPRESSION "README.md: not an RHP replay")

# Games across sites: real processes, real ENet sockets on loopback, and the
# rhp-netcond UDP conditioner between the sites and the server. Each test has
# its own ports. The fuzz build skips them: it exists to fuzz the parsers, and
# the release and asan builds already play these games.
if(NOT RHP_LIBFUZZER)
  set(net_dir ${CMAKE_CURRENT_SOURCE_DIR}/net)
  set(net_work ${CMAKE_CURRENT_BINARY_DIR}/net)
  set(net_matrix_a "latency=250,jitter=250,loss=5%,dup=10%")
  set(net_matrix_b "latency=250,jitter=100,loss=25%,dup=25%")
  set(net_matrix_c "latency=50,loss=10%,reorder=2%")
  set(port 7900)
  foreach(case a b c)
    add_test(NAME e2e.net_matrix_${case}
             COMMAND ${net_dir}/net_game.sh $<TARGET_FILE:rhp> $<TARGET_FILE:rhp_netcond> ${net_work}/matrix_${case}
                     ${port} ${net_matrix_${case}} 3 600 "--bot-errors 0"
                     --scenario pointing --seed 3 --max-seconds 30)
    set_tests_properties(e2e.net_matrix_${case} PROPERTIES TIMEOUT 240
      PASS_REGULAR_EXPRESSION "net game: 3 sites, faults .*: identical transcripts")
    math(EXPR port "${port} + 10")
  endforeach()
  add_test(NAME e2e.net_classroom_30
           COMMAND ${net_dir}/net_game.sh $<TARGET_FILE:rhp> $<TARGET_FILE:rhp_netcond> ${net_work}/classroom
                   7930 none 30 600 "--bot-errors 0" --scenario lesson:introductions --seed 3)
  set_tests_properties(e2e.net_classroom_30 PROPERTIES TIMEOUT 300
    PASS_REGULAR_EXPRESSION "net game: 30 sites, faults none: identical transcripts")
  add_test(NAME e2e.net_kill_rejoin COMMAND ${net_dir}/kill_rejoin.sh $<TARGET_FILE:rhp> ${net_work}/kill 7940)
  set_tests_properties(e2e.net_kill_rejoin PROPERTIES TIMEOUT 180 PASS_REGULAR_EXPRESSION "rejoined at tick")
  add_test(NAME e2e.net_desync COMMAND ${net_dir}/desync.sh $<TARGET_FILE:rhp> ${net_work}/desync 7950)
  set_tests_properties(e2e.net_desync PROPERTIES TIMEOUT 180 PASS_REGULAR_EXPRESSION "found, dumped and recovered")
  add_test(NAME e2e.net_intruders COMMAND ${net_dir}/intruders.sh $<TARGET_FILE:rhp> ${net_work}/intruders 7960)
  set_tests_properties(e2e.net_intruders PROPERTIES TIMEOUT 180 PASS_REGULAR_EXPRESSION "wrong code refused")
  # Voice across 4 sites: bots speak (espeak-ng) by voice alone through 5 % loss and 100 ms jitter.
  add_test(NAME e2e.voice_game
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/voice/voice_game.sh $<TARGET_FILE:rhp> $<TARGET_FILE:rhp_netcond>
                   ${CMAKE_CURRENT_BINARY_DIR}/voice/game 7970 "latency=40,jitter=100,loss=5%")
  set_tests_properties(e2e.voice_game PROPERTIES TIMEOUT 240 PASS_REGULAR_EXPRESSION "voice game: 4 sites")
endif()

# `rhp bench net`: a real game over ENet on loopback, 3 sites, bots acting then silent.
add_test(NAME e2e.bench_net_json COMMAND rhp bench net --participants 3 --seconds 3 --json)
set_tests_properties(e2e.bench_net_json PROPERTIES
  PASS_REGULAR_EXPRESSION "\\{\"benchmark\":\"net\",\"phase\":\"play\",.*\"participants\":3,.*\"host_wire_out_bps_per_participant\":[1-9][0-9.]*,.*\"command_delay_ms_median\":[0-9.]+.*\n\\{\"benchmark\":\"net\",\"phase\":\"idle\""
  FAIL_REGULAR_EXPRESSION "RHP_ASSERT")

# Acquisition and symbolization as a user runs them: the scripted performer
# written out by `rhp capture-sim` and read back by `rhp symbolize` (from BVH;
# from two rendered, calibrated video files), and a headless game whose P1 is
# a BVH after a broken camera in the input chain was left out.
set(acq_dir ${CMAKE_CURRENT_SOURCE_DIR}/acquire)
set(acq_work ${CMAKE_CURRENT_BINARY_DIR}/acquire)
add_test(NAME e2e.symbolize_bvh COMMAND bash ${acq_dir}/symbolize.sh $<TARGET_FILE:rhp> ${acq_work}/bvh bvh)
set_tests_properties(e2e.symbolize_bvh PROPERTIES PASS_REGULAR_EXPRESSION "ok: seated situation"
                     FAIL_REGULAR_EXPRESSION "FAIL|RHP_ASSERT")
add_test(NAME e2e.play_body_input_fallback COMMAND bash ${acq_dir}/symbolize.sh $<TARGET_FILE:rhp> ${acq_work}/play play)
set_tests_properties(e2e.play_body_input_fallback PROPERTIES PASS_REGULAR_EXPRESSION "ok: the game ran"
                     FAIL_REGULAR_EXPRESSION "FAIL|RHP_ASSERT")
add_test(NAME e2e.symbolize_video
         COMMAND ${CMAKE_COMMAND} -E env
                 "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/game/render/lsan.supp:print_suppressions=0"
                 ${RHP_FLOCK} /tmp/rhp-render-xvfb.lock ${RHP_XVFB_RUN} -a -s "-screen 0 1280x720x24 -noreset"
                 bash ${acq_dir}/symbolize.sh $<TARGET_FILE:rhp> ${acq_work}/video video)
set_tests_properties(e2e.symbolize_video PROPERTIES PASS_REGULAR_EXPRESSION "ok: all 6 scripted symbols"
                     FAIL_REGULAR_EXPRESSION "FAIL|RHP_ASSERT")
add_test(NAME e2e.bench_bandwidth_json COMMAND rhp bench bandwidth --json)
set_tests_properties(e2e.bench_bandwidth_json PROPERTIES
  PASS_REGULAR_EXPRESSION "^\\{\"benchmark\":\"bandwidth\",.*\"symbol_bytes_per_s\":[1-9][0-9.]*,\"raw_bytes_per_s\":5400\\.0,\"ratio\":0\\.0[0-9]+"
  FAIL_REGULAR_EXPRESSION "RHP_ASSERT")
add_test(NAME e2e.symbolize_bad_bvh COMMAND rhp symbolize ${PROJECT_SOURCE_DIR}/README.md --json)
set_tests_properties(e2e.symbolize_bad_bvh PROPERTIES PASS_REGULAR_EXPRESSION "README.md:1: ")

# voice
# Spoken words as symbols: espeak-ng's "A", "B", "C" through `rhp symbolize --audio`,
# and a wrong-rate WAV and a garbage file refused.
add_test(NAME e2e.symbolize_audio COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/voice/symbolize_audio.sh $<TARGET_FILE:rhp>
                                          ${CMAKE_CURRENT_BINARY_DIR}/voice/symbolize_audio)
set_tests_properties(e2e.symbolize_audio PROPERTIES PASS_REGULAR_EXPRESSION "ok: say A B C"
                     FAIL_REGULAR_EXPRESSION "FAIL|RHP_ASSERT")
