//! Regression: a map of more than 2²⁷ voxels (a 600 × 560 × 640 Warframe-style map, 215 M
//! voxels) was refused with "dims [600, 560, 640] give 215040000 voxels, but the mask has
//! 215040000": the cap and the length check shared one message. The cap is now the lattice's
//! (2³² − 2 cells), what a caller can afford is for it to decide, and a mask of the wrong
//! length is still refused with both counts.

use obstacles::shape::occupancy::VoxelMap;

#[test]
fn a_map_beyond_two_to_the_27_voxels_is_read() {
    let dims = [1024, 1024, 129]; // 135.3 M voxels, just over 2²⁷
    let n: usize = dims.iter().product();
    assert!(n > 1 << 27);
    let mut mask = vec![false; n];
    let last = n - 1;
    mask[0] = true;
    mask[last] = true;
    let m = VoxelMap::from_mask([0.0; 3], 0.5, dims, mask).expect("a 135 M-voxel map");
    // The two occupied voxels, found by their centres and listed; a voxel between is free.
    assert_eq!(m.occupied(), &[0, last]);
    assert!(m.contains([0.25, 0.25, 0.25], 0.0));
    assert!(m.contains([511.75, 511.75, 64.25], 0.0));
    assert!(!m.contains([256.0, 256.0, 32.0], 0.0));
}

#[test]
fn a_mask_of_the_wrong_length_names_both_counts() {
    let e = VoxelMap::from_mask([0.0; 3], 1.0, [4, 4, 4], vec![false; 63]).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("64 voxels, but the mask has 63"), "{msg}");
}
