# The air: its exp and log, the atmospheres against their tables, drag against a closed form.
rg_cmocka(test_air SOURCES test_air.c TESTS
  exp_and_log_match_libm_within_2_ulp_in_double_and_2e_7_relative_in_float
  us1976_density_matches_the_standards_table_at_0_1_2_5_11_and_20_km
  mars_has_about_0_015_kg_m3_at_the_surface_and_none_and_constant_are_flat
  vertical_flight_with_drag_matches_the_tanh_closed_form_to_1e_6_under_rk4
  a_centre_of_pressure_ahead_turns_the_nose_away_from_the_relative_wind_and_behind_into_it
  takeoff_air_is_bit_identical_at_1_and_2_threads_in_both_precisions_and_finite
)
rg_sees(test_air PRIVATE env) # the air's rows and functions (env/air.h, env/rhs.h)
