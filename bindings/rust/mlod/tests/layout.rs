//! Every struct mlod-sys declares has the library's layout (tests/abi/print_layout.c): its
//! fields in C order at the same offsets (a prefix when mlod.h appended fields since, which
//! is compatible), and a size no larger than the library's (equal when every field is declared).
mod common;

use std::collections::HashMap;

#[test]
fn declared_structs_match_the_library() {
    let text = std::fs::read_to_string(common::env("MLOD_ABI_LAYOUT")).unwrap();
    let mut sizes = HashMap::new();
    let mut offsets: HashMap<String, Vec<(String, usize)>> = HashMap::new();
    for line in text.lines() {
        let parts: Vec<&str> = line.split_whitespace().collect();
        match parts.as_slice() {
            ["size", name, size] => {
                sizes.insert(name.to_string(), size.parse::<usize>().unwrap());
            }
            ["offset", name, field, offset] => {
                offsets.entry(name.to_string()).or_default().push((field.to_string(), offset.parse().unwrap()))
            }
            _ => panic!("unexpected layout line {:?}", line),
        }
    }
    assert!(sizes.len() >= 20);
    for (name, size, fields) in mlod::sys::layouts() {
        let library_size = *sizes.get(name).unwrap_or_else(|| panic!("the library has no struct {}", name));
        let library_fields = &offsets[name];
        // a C field named like a Rust keyword is declared as a raw identifier (r#type)
        let declared: Vec<(String, usize)> =
            fields.iter().map(|(f, o)| (f.trim_start_matches("r#").to_string(), *o)).collect();
        assert!(declared.len() <= library_fields.len(), "{} declares more fields than the library has", name);
        assert_eq!(&declared[..], &library_fields[..declared.len()], "fields of {}", name);
        if declared.len() == library_fields.len() {
            assert_eq!(size, library_size, "size of {}", name);
        } else {
            assert!(size <= library_size, "size of {}", name);
            eprintln!("note: {} is declared as a prefix ({} of {} fields)", name, declared.len(), library_fields.len());
        }
    }
}
