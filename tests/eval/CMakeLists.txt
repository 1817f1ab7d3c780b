# Unit tests of eval/: one executable per source file under test. (The Allan
# deviation's tests live with the IMU model's, in tests/sensors/.)
gauntlet_test(eval_metrics_test SOURCES metrics_test.cpp LIBS gauntlet_eval)
gauntlet_test(eval_stats_test SOURCES stats_test.cpp LIBS gauntlet_eval)
gauntlet_test(eval_assertion_eval_test SOURCES assertion_eval_test.cpp LIBS gauntlet_eval)
gauntlet_test(eval_diagnostics_metrics_test SOURCES diagnostics_metrics_test.cpp LIBS gauntlet_eval)
gauntlet_test(eval_engine_metrics_test SOURCES engine_metrics_test.cpp LIBS gauntlet_eval)
