//! LoD cache files (docs/cache_format.md): a saved type loads back bit for bit, from a file
//! and from memory, and drives characters exactly as the built one; a bad file is an Err
//! with the library's message naming it.
mod common;

use common::{cesium, cesium_type, TempDir};
use mlod::{Character, CharacterType, Context, ContextOptions, ErrorKind, Frame};

type Outputs = Vec<(Vec<f32>, Vec<u32>, Vec<f32>)>;

/// Skinned positions, index buffer and palette of a near (full detail) and a far (reduced
/// levels) character of `kind` in a crowd of its own, after a few frames (one context per
/// type: the same slots, so the same update schedule).
fn outputs(kind: &CharacterType<'_>) -> Outputs {
    let options = ContextOptions { max_characters: 2, metric: mlod::sys::MLOD_LOD_DISTANCE, ..Default::default() };
    let mut crowd = Context::for_types(&[kind], &options).unwrap();
    let ids: Vec<_> = [3.0f32, 60.0]
        .iter()
        .map(|x| crowd.spawn(&Character { position: [*x, 0.0, 0.0], time: 0.25, ..Default::default() }))
        .collect::<Result<_, _>>()
        .unwrap();
    for _ in 0..4 {
        crowd.begin_frame(&Frame { eye: [0.0, 1.5, 0.0], dt: 1.0 / 30.0, ..Default::default() }).unwrap();
        crowd.update_all().unwrap();
    }
    let info = *crowd.info();
    let mut scratch = crowd.new_scratch();
    ids.iter()
        .map(|id| {
            let mut positions = vec![0f32; 3 * info.vertex_buffer_size as usize];
            crowd.skin(*id, &mut scratch, &mut positions, None).unwrap();
            let mut indices = vec![0u32; info.max_index_count as usize];
            let n = crowd.write_indices(*id, &mut indices).unwrap();
            indices.truncate(n);
            let mut palette = vec![0f32; 16 * info.joint_count as usize];
            crowd.palette(*id, &mut palette).unwrap();
            (positions, indices, palette)
        })
        .collect()
}

/// Bit for bit (f32 compared by bit pattern); no giant dump on failure.
fn same_bits(a: &Outputs, b: &Outputs) -> bool {
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    a.len() == b.len()
        && a.iter().zip(b.iter()).all(|(x, y)| bits(&x.0) == bits(&y.0) && x.1 == y.1 && bits(&x.2) == bits(&y.2))
}

#[test]
fn saved_type_loads_back_and_drives_characters_identically() {
    let built = cesium_type();
    let bytes = built.to_bytes().unwrap();
    assert_eq!(&bytes[..8], b"MLODTYPE");
    assert_eq!(bytes.len(), built.cache_size().unwrap());

    let from_memory = CharacterType::from_bytes(&bytes).unwrap();
    let dir = TempDir::new("cache");
    let path = dir.0.join("cesium.mlod");
    from_memory.save(&path).unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), bytes);
    let from_file = CharacterType::load(&path).unwrap();
    for loaded in [&from_memory, &from_file] {
        assert_eq!(loaded.to_bytes().unwrap(), bytes);
        assert_eq!(loaded.info().level_count, built.info().level_count);
        assert_eq!(loaded.info().vertex_buffer_size, built.info().vertex_buffer_size);
    }
    let want = outputs(built);
    assert!(same_bits(&outputs(&from_memory), &want), "the type loaded from memory drives characters as the built one");
    assert!(same_bits(&outputs(&from_file), &want), "the type loaded from the file drives characters as the built one");
    assert!(want[1].1.len() < want[0].1.len(), "the far character is at a reduced mesh level");

    // save_to_slice: exactly the bytes; a short slice is refused before anything is written
    let mut exact = vec![0u8; bytes.len()];
    assert_eq!(built.save_to_slice(&mut exact).unwrap(), bytes.len());
    assert_eq!(exact, bytes);
    let mut short = vec![7u8; bytes.len() - 1];
    let err = built.save_to_slice(&mut short).unwrap_err();
    assert_eq!(err.kind, ErrorKind::InvalidArgument);
    assert!(err.message.contains(&format!("need at least {}", bytes.len())), "{}", err);
    assert!(short.iter().all(|b| *b == 7));
}

#[test]
fn corrupt_cache_files_are_errs_naming_the_file() {
    let bytes = cesium_type().to_bytes().unwrap();
    let dir = TempDir::new("corrupt");
    let write = |name: &str, data: &[u8]| {
        let path = dir.0.join(name);
        std::fs::write(&path, data).unwrap();
        path
    };
    let mut flipped = bytes.clone();
    let middle = flipped.len() / 2;
    flipped[middle] ^= 0x40;
    let mut version = bytes.clone();
    version[8] ^= 0x09; // the format version follows the 8-byte magic
    let cases = [
        ("truncated.mlod", write("truncated.mlod", &bytes[..bytes.len() / 3]), ErrorKind::InvalidFormat),
        ("header-only.mlod", write("header-only.mlod", &bytes[..12]), ErrorKind::InvalidFormat),
        ("flipped.mlod", write("flipped.mlod", &flipped), ErrorKind::InvalidFormat),
        ("version.mlod", write("version.mlod", &version), ErrorKind::VersionMismatch),
        ("a.glb", cesium(), ErrorKind::InvalidFormat), // not a cache file
        ("no-such-file.mlod", dir.0.join("no-such-file.mlod"), ErrorKind::FileNotFound),
    ];
    for (name, path, kind) in cases.iter() {
        let err = CharacterType::load(path).err().unwrap_or_else(|| panic!("{} loads", name));
        assert_eq!(err.kind, *kind, "{}: {}", name, err);
        let shown = if *name == "a.glb" { "CesiumMan.glb" } else { name };
        assert!(err.message.contains(shown), "{}: the message names the file: {}", name, err);
        assert_eq!(err.call, "mlod_character_type_load");
    }
    // From memory: the same refusals, the message says "memory".
    for data in [&bytes[..bytes.len() / 3], &flipped[..], &[][..]] {
        let err = CharacterType::from_bytes(data).err().expect("a corrupt buffer loads");
        assert_eq!(err.kind, ErrorKind::InvalidFormat, "{}", err);
        assert!(err.message.contains("memory"), "{}", err);
    }
    let err = CharacterType::load("bad\0name.mlod").err().expect("a NUL in a path is taken");
    assert_eq!(err.kind, ErrorKind::InvalidArgument);
    let kind = CharacterType::from_bytes(&bytes).unwrap();
    let err = kind.save(dir.0.join("no-such-dir").join("x.mlod")).unwrap_err();
    assert_eq!(err.kind, ErrorKind::Io, "{}", err);
    assert!(err.message.contains("no-such-dir"), "{}", err);
}
