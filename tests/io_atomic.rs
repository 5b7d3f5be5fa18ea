//! Output files are written atomically: a temporary file beside the target, then a rename,
//! so that no reader (and no interrupted run) ever sees a truncated file.

use hopper::io::write_text;

#[test]
fn writes_replace_whole_files_and_leave_no_temporaries() {
    let dir = std::env::temp_dir().join(format!("hopper-test-atomic-{}", std::process::id()));
    let path = dir.join("nested/solution.json");
    write_text(&path, &"x".repeat(100_000)).unwrap();
    write_text(&path, "short").unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "short");
    let names: Vec<String> = std::fs::read_dir(path.parent().unwrap())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec!["solution.json".to_string()]);
    // A directory in the way is an error naming the file, and leaves nothing behind.
    let blocked = dir.join("nested");
    let e = write_text(&blocked, "x").unwrap_err();
    assert!(e.to_string().contains("nested"), "{e}");
    let names: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert_eq!(names.len(), 1);
    std::fs::remove_dir_all(&dir).ok();
}
