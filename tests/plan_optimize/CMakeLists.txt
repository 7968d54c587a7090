# Plan search (src/workflows/dtg/plan_optimize): its closed-form information against plan design (the
# joint fit's covariance), the exchange search against exact enumeration, the order against
# drift by simulation, the plan writer's round trip, the command.
dtg_add_test(plan_optimize_test
  SOURCES information_test.cc kinematic_information_test.cc search_test.cc drift_test.cc optimize_cli_test.cc
          options_test.cc
  LIBS dtg_app)
