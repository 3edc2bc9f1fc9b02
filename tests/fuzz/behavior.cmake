# rhp::behavior parsers of outside data: the behavior model file and the action
# planner's save state (which arrives from the network when a site joins late).
rhp_fuzz(behavior_model SOURCES ${CMAKE_CURRENT_LIST_DIR}/behavior_model_fuzz.cpp DEPS rhp::behavior)
rhp_fuzz(planner_state SOURCES ${CMAKE_CURRENT_LIST_DIR}/planner_state_fuzz.cpp DEPS rhp::behavior)
