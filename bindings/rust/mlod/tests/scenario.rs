//! The bindings' shared scenario (docs/bindings.md): the same hash as samples/host_c
//! --checksum; then the error paths give Err with the library's message.
mod common;

use common::{cesium, cesium_type, env, fnv1a64, FNV_OFFSET};
use mlod::{Asset, Character, Context, ContextOptions, ErrorKind, Frame};

#[test]
fn shared_scenario_hash_equals_host_c() {
    let asset = Asset::load(cesium()).unwrap();
    let options = ContextOptions { max_characters: 100, metric: mlod::sys::MLOD_LOD_DISTANCE, ..Default::default() };
    run_scenario(Context::for_types(&[cesium_type()], &options).unwrap()); // type, then context
    run_scenario(Context::new(&asset, &options).unwrap()); // the deprecated one-call context
}

fn run_scenario(mut crowd: Context<'_>) {
    let want = std::fs::read_to_string(env("MLOD_SCENARIO_CHECKSUM")).unwrap();
    let want: Vec<&str> = want.split_whitespace().collect();
    let ids: Vec<_> = (0..100)
        .map(|i| {
            crowd.spawn(&Character { position: [1.0 + 2.0 * i as f32, 0.0, 0.0], time: i as f32 / 64.0,
                                     ..Default::default() })
        })
        .collect::<Result<_, _>>()
        .unwrap();
    for _ in 0..60 {
        crowd.begin_frame(&Frame { eye: [0.0, 1.5, 0.0], dt: 1.0 / 64.0, ..Default::default() }).unwrap();
        crowd.update_all().unwrap();
    }
    let info = *crowd.info();
    let mut indices = vec![0u32; info.max_index_count as usize];
    let n = crowd.write_indices(ids[30], &mut indices).unwrap();
    let mut positions = vec![0f32; 3 * info.vertex_buffer_size as usize];
    let mut scratch = crowd.new_scratch();
    crowd.skin(ids[30], &mut scratch, &mut positions, None).unwrap();
    let hash = fnv1a64(fnv1a64(FNV_OFFSET, indices[..n].iter().copied()), positions.iter().map(|p| p.to_bits()));
    assert_eq!(n.to_string(), want[1]);
    assert_eq!(info.vertex_buffer_size.to_string(), want[2]);
    assert_eq!(format!("{:016x}", hash), want[0]);
    assert!(n < 3 * 4672, "character 30 (61 m) is at a reduced mesh level");
}

#[test]
fn missing_file_is_err_with_the_path() {
    let path = cesium().with_file_name("no-such-file.glb");
    let err = Asset::load(&path).err().expect("a missing file loads");
    assert_eq!(err.kind, ErrorKind::FileNotFound);
    assert!(err.message.contains("no-such-file.glb"), "{}", err);
}

#[test]
fn truncated_file_is_err_with_the_path() {
    let dir = std::env::temp_dir().join(format!("mlod-rust-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("truncated.glb");
    let bytes = std::fs::read(cesium()).unwrap();
    std::fs::write(&path, &bytes[..4096]).unwrap();
    let err = Asset::load(&path).err().expect("a truncated file loads");
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(err.kind == ErrorKind::InvalidFormat || err.kind == ErrorKind::Io, "{}", err);
    assert!(err.message.contains("truncated.glb"), "{}", err);
}

#[test]
fn call_order_and_a_full_pool_are_errs() {
    let mut crowd = Context::for_types(&[cesium_type()], &ContextOptions { max_characters: 1, ..Default::default() }).unwrap();
    crowd.spawn(&Character::default()).unwrap();
    assert_eq!(crowd.update_all().unwrap_err().kind, ErrorKind::CallOrder); // before the first begin_frame
    assert_eq!(crowd.spawn(&Character::default()).unwrap_err().kind, ErrorKind::LimitExceeded);
}

#[test]
fn stale_id_is_err_invalid_handle() {
    let mut crowd = Context::for_types(&[cesium_type()], &ContextOptions { max_characters: 2, ..Default::default() }).unwrap();
    let a = crowd.spawn(&Character::default()).unwrap();
    crowd.despawn(a).unwrap();
    let b = crowd.spawn(&Character::default()).unwrap();
    let err = crowd.lod(a).err().expect("a stale id works");
    assert_eq!(err.kind, ErrorKind::InvalidHandle);
    assert!(err.message.contains("stale"), "{}", err);
    assert_eq!(crowd.lod(b).unwrap().level, [0, 0, 0]);
}

#[test]
fn short_slices_are_refused_before_the_call() {
    let mut crowd = Context::for_types(&[cesium_type()], &ContextOptions { max_characters: 1, ..Default::default() }).unwrap();
    let id = crowd.spawn(&Character::default()).unwrap();
    let mut scratch = crowd.new_scratch();
    let mut small = vec![7f32; 30];
    let err = crowd.skin(id, &mut scratch, &mut small, None).err().expect("a short slice is taken");
    assert_eq!(err.kind, ErrorKind::InvalidArgument);
    assert!(err.message.contains("positions: 30 elements"), "{}", err);
    assert!(small.iter().all(|v| *v == 7.0));
    let mut palette = vec![0f32; 16];
    assert!(crowd.palette(id, &mut palette).is_err());
    let mut indices = vec![0u32; 3];
    let err = crowd.write_indices(id, &mut indices).err().expect("3 indices hold a whole mesh");
    assert_eq!(err.kind, ErrorKind::InvalidArgument); // the library's own capacity check
}
