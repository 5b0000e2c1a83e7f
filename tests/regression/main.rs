//! Regression tests, one module per bug, each named by what it catches and opening with a
//! comment on the bug (what the input was, what went wrong, what holds now).

mod extreme_aspect_workspace;
mod huge_robot_radius;
mod huge_time_limit;
mod motion_faster_than_the_workspace;
mod newline_in_field_name;
mod reference_off_the_cell_centre;
mod sliver_workspace;
mod spinning_long_capsule;
mod thin_torus;
