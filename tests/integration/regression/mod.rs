//! Regression tests, one module per bug, each named by what it catches and opening with a
//! comment on the bug (what the input was, what went wrong, what holds now). The one
//! exception is the C ABI's (`crates/chi-ffi/tests/regression_wrapping_lengths.rs`): calling
//! the ABI takes `unsafe`, which this crate forbids.

mod big_maps_beyond_the_exact_table;
mod closed_stdout_and_long_csv_keys;
mod discs_crossing_in_space_time;
mod edge_memo_within_the_byte_cap;
mod error_bars_near_the_singularity;
mod extreme_aspect_workspace;
mod heuristic_within_the_byte_cap;
mod huge_robot_radius;
mod huge_time_limit;
mod map_beyond_two_to_the_27_voxels;
mod more_classes_than_a_hole_free_map_has;
mod motion_faster_than_the_workspace;
mod newline_in_field_name;
mod planner_memory_across_queries;
mod primitive_skeleton_missing_a_hole;
mod reference_class_refused_by_the_filters;
mod reference_off_the_cell_centre;
mod returned_chi_and_keys_within_the_byte_cap;
mod rotating_mesh_passed_through_by_the_swept_test;
mod sliver_workspace;
mod solid_angle_branch_next_to_a_face;
mod spinning_long_capsule;
mod start_at_the_goal;
mod thin_torus;
mod time_step_out_of_proportion;
mod unreachable_goal;
mod verify_catches_wrong_keys;
