# The mapper needs no display and no GL.
rhp_test(game_ui_tests SOURCES input_test.cpp DEPS game::ui)