//! The per-layer wrappers and the parallel update, against the real library.
mod common;

use common::{cesium, cesium_type};
use mlod::{Asset, Character, CharacterType, Context, ContextOptions, ErrorKind, Frame, MeshLod, MotionLod, SkeletonLod};

#[test]
fn skeleton_mesh_and_motion_layers() {
    let asset = Asset::load(cesium()).unwrap();
    let skeleton = SkeletonLod::new(&asset).unwrap();
    let labels = skeleton.labels().unwrap();
    let mut reduced = skeleton.reduced().unwrap();
    reduced.extract(mlod::sys::MLOD_ALL_CLIPS, 1.0).unwrap();
    let kept = reduced.kept_joints().unwrap();
    // t = 1 is the coarsest level: roots and hubs always stay (the default measured order may drop the rest).
    let must_stay: Vec<u16> = (0..labels.len() as u16).filter(|j| matches!(labels[*j as usize], 0 | 2 | 3)).collect();
    assert!(must_stay.iter().all(|j| kept.contains(j)));
    assert!(kept.len() < labels.len());
    assert_eq!(reduced.extract(0, 2.0).unwrap_err().kind, ErrorKind::InvalidArgument);

    let mesh = MeshLod::new(&asset, 0).unwrap();
    let mut state = mesh.state().unwrap();
    let mut source = vec![0u32; 3 * 4672];
    assert_eq!(state.write_indices(&mut source).unwrap(), 3 * 4672);
    state.apply(0).unwrap();
    assert_eq!(state.level().unwrap().applied_count, 1);
    state.undo(0).unwrap();
    let mut again = vec![0u32; 3 * 4672];
    state.write_indices(&mut again).unwrap();
    assert_eq!(source, again);
    state.set_triangle_ratio(0.5).unwrap();
    assert!(state.level().unwrap().triangle_count <= 2336);

    let motion = MotionLod::new(&asset, 0).unwrap();
    let levels = motion.level_count().unwrap();
    assert!(levels > 1);
    let (mut a, mut b) = (vec![0f32; 10 * 19], vec![0f32; 10 * 19]);
    let mut cursor = 0u32;
    motion.sample(levels - 1, 0.4, 0, Some(&mut cursor), &mut a).unwrap();
    motion.sample(levels - 1, 0.4, 0, None, &mut b).unwrap();
    assert_eq!(a, b);
    assert_eq!(MotionLod::new(&asset, 7).err().unwrap().kind, ErrorKind::NotFound);
}

fn palettes(threads: u32) -> Vec<f32> {
    let mut crowd = Context::for_types(&[cesium_type()], &ContextOptions { max_characters: 64, ..Default::default() })
        .unwrap();
    let ids: Vec<_> = (0..64)
        .map(|i| crowd.spawn(&Character { position: [1.0 + 3.0 * i as f32, 0.0, 0.0], ..Default::default() }))
        .collect::<Result<_, _>>()
        .unwrap();
    let mut scratches: Vec<_> = (0..threads).map(|_| crowd.new_scratch()).collect();
    for _ in 0..5 {
        crowd.begin_frame(&Frame { eye: [0.0, 1.5, 0.0], dt: 1.0 / 30.0, ..Default::default() }).unwrap();
        let ranges = crowd.split_update(threads);
        std::thread::scope(|s| {
            for (mut range, scratch) in ranges.into_iter().zip(scratches.iter_mut()) {
                s.spawn(move || range.run(scratch).unwrap());
            }
        });
    }
    let joints = crowd.info().joint_count as usize;
    let mut out = vec![0f32; 16 * joints * ids.len()];
    for (i, id) in ids.iter().enumerate() {
        crowd.palette(*id, &mut out[16 * joints * i..16 * joints * (i + 1)]).unwrap();
    }
    out
}

#[test]
fn parallel_ranges_equal_one_range() {
    assert_eq!(palettes(1), palettes(4));
}

#[test]
fn mixed_types_share_one_crowd() {
    let asset = Asset::load(cesium()).unwrap();
    let fine = cesium_type();
    let coarse = CharacterType::new(&asset, [2, 2, 2]).unwrap();
    assert_eq!(coarse.info().level_count, [2, 2, 2]);
    assert_eq!(fine.level_error(mlod::sys::MLOD_LAYER_MESH, 0, 0).unwrap().max_error_m, 0.0);
    let fine_levels = fine.info().level_count;
    assert!(fine_levels.iter().all(|&n| n >= 4));
    let last_mesh = fine_levels[mlod::sys::MLOD_LAYER_MESH as usize] - 1;
    assert!(fine.level_error(mlod::sys::MLOD_LAYER_MESH, 0, last_mesh).unwrap().max_error_m > 0.0);
    let options = ContextOptions { max_characters: 4, metric: mlod::sys::MLOD_LOD_DISTANCE, ..Default::default() };
    let mut crowd = Context::for_types(&[fine, &coarse], &options).unwrap();
    assert_eq!(crowd.info().type_count, 2);
    let far = [200.0, 0.0, 0.0];
    let a = crowd.spawn(&Character { position: far, ..Default::default() }).unwrap();
    let b = crowd.spawn(&Character { position: far, type_index: 1, ..Default::default() }).unwrap();
    crowd.begin_frame(&Frame { dt: 0.1, ..Default::default() }).unwrap();
    crowd.update_all().unwrap();
    // Far away: each character at its type's coarsest level.
    let coarsest = fine_levels.map(|n| n - 1);
    assert_eq!(crowd.lod(a).unwrap().level, coarsest);
    assert_eq!(crowd.lod(b).unwrap().level, [1, 1, 1]);
    assert_eq!(crowd.get(b).unwrap().type_index, 1);
    let err = crowd.spawn(&Character { type_index: 2, ..Default::default() }).unwrap_err();
    assert_eq!(err.kind, ErrorKind::InvalidArgument);
    assert_eq!(Context::for_types(&[], &ContextOptions::default()).err().unwrap().kind, ErrorKind::InvalidArgument);
    let mut positions = vec![0f32; 3 * fine.info().vertex_buffer_size as usize];
    fine.vertex_positions(&mut positions).unwrap();
    assert!(positions.iter().any(|p| *p != 0.0));
}

#[test]
fn thread_safety_traits_follow_mlod_h() {
    // Immutable builds are shared; a context's reads are shared (&self), its changes exclusive.
    fn shared<T: Send + Sync>() {}
    fn movable<T: Send>() {}
    shared::<Asset>();
    shared::<CharacterType<'static>>();
    shared::<SkeletonLod<'static>>();
    shared::<MotionLod<'static>>();
    shared::<MeshLod<'static>>();
    shared::<Context<'static>>();
    movable::<mlod::MeshState<'static>>(); // one thread at a time: Send, not Sync
    movable::<mlod::ReducedSkeleton<'static>>();
    movable::<mlod::RangeUpdate<'static>>();
}

#[test]
fn the_view_reaches_the_library() {
    // Screen-error metric (the default): a non-unit forward is refused, a unit one with the
    // viewport width taken.
    let mut crowd = Context::for_types(&[cesium_type()], &ContextOptions { max_characters: 1, ..Default::default() }).unwrap();
    crowd.spawn(&Character { position: [0.0, 0.0, -20.0], ..Default::default() }).unwrap();
    let bad = Frame { dt: 0.1, forward: [0.0, 0.0, -2.0], viewport_width: 1920.0, ..Default::default() };
    assert_eq!(crowd.begin_frame(&bad).unwrap_err().kind, ErrorKind::InvalidArgument);
    crowd.begin_frame(&Frame { dt: 0.1, forward: [0.0, 0.0, -1.0], viewport_width: 1920.0, ..Default::default() }).unwrap();
    crowd.update_all().unwrap();
}

#[test]
fn skeleton_hold_and_order_options() {
    // The paper's bind freeze: every removed joint's entry is its kept ancestor's, bit for bit
    // (docs/skeleton_lod.md); the default clip-mean hold keeps the clip's bend instead.
    let asset = Asset::load(cesium()).unwrap();
    let coarse = |hold: u32, order: u32| {
        let skeleton = SkeletonLod::with_options(&asset, hold, order).unwrap();
        let mut reduced = skeleton.reduced().unwrap();
        reduced.extract(0, 1.0).unwrap();
        let mut palette = vec![0f32; 16 * 19];
        reduced.evaluate_palette(0, 0.5, 0, &mut palette).unwrap();
        let kept = reduced.kept_joints().unwrap();
        let entry = |j: usize| palette[16 * j..16 * (j + 1)].to_vec();
        let removed: Vec<bool> = (0..19u16)
            .filter(|j| !kept.contains(j))
            .map(|j| kept.iter().any(|&k| entry(k as usize) == entry(j as usize)))
            .collect();
        removed
    };
    let paper = coarse(mlod::sys::MLOD_SKELETON_HOLD_BIND, mlod::sys::MLOD_SKELETON_ORDER_ENERGY);
    assert!(!paper.is_empty() && paper.iter().all(|&same| same));
    let mean = coarse(mlod::sys::MLOD_SKELETON_HOLD_CLIP_MEAN, mlod::sys::MLOD_SKELETON_ORDER_MEASURED);
    assert!(mean.iter().any(|&same| !same));
    let skeleton = SkeletonLod::new(&asset).unwrap();
    let count = skeleton.level_count(0).unwrap();
    let levels: Vec<_> = (0..count).map(|l| skeleton.level_info(0, l).unwrap()).collect();
    assert_eq!((levels[0].kept_count, levels[0].max_error_m), (19, 0.0));
    for pair in levels.windows(2) {
        assert!(pair[1].kept_count < pair[0].kept_count && pair[1].max_error_m >= pair[0].max_error_m);
        assert!(pair[1].max_error_m >= pair[1].rms_error_m);
    }
    assert_eq!(skeleton.level_info(0, count).unwrap_err().kind, ErrorKind::NotFound);
    let err = SkeletonLod::with_options(&asset, 99, 0).err().unwrap();
    assert_eq!(err.kind, ErrorKind::InvalidArgument);
}

#[test]
fn baked_palettes_are_reported() {
    // Types bake their clips' palettes by default; at 40 m the default controller keeps
    // CesiumMan's skeleton whole and poses it from them (their error is far below a pixel).
    let fine = cesium_type();
    assert!(fine.info().baked_palette_bytes > 0);
    let motion = fine.level_error(mlod::sys::MLOD_LAYER_MOTION, 0, 0).unwrap();
    assert!(motion.baked_bytes > 0 && motion.baked_max_error_m >= motion.baked_rms_error_m);
    let mut crowd = Context::for_types(&[fine], &ContextOptions { max_characters: 1, ..Default::default() }).unwrap();
    let a = crowd.spawn(&Character { position: [40.0, 0.0, 0.0], ..Default::default() }).unwrap();
    crowd.begin_frame(&Frame { dt: 0.1, ..Default::default() }).unwrap();
    crowd.update_all().unwrap();
    assert_eq!(crowd.lod(a).unwrap().baked, 1);
}
