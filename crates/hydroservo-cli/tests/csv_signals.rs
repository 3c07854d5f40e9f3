//! An open-loop command read from a CSV file, through the real binary: a
//! first row that starts like numbers is data (a typo there is an error
//! naming the file, row and column, not a header dropped in silence), a
//! byte-order mark is skipped, and a third column is refused.

mod common;

use std::fs;
use std::path::Path;

use common::{hydroservo_in, read_csv, stderr};

/// An actuator driven open loop by `file`.
fn scenario(dir: &Path, file: &str, body: &[u8]) {
    fs::write(dir.join(file), body).unwrap();
    let text = format!(
        "duration = 0.2\n[plant]\nkind = \"actuator\"\n[hss1.reference]\nkind = \"none\"\n\
         [hss1.control]\nkind = \"open-loop\"\nsignal = \"csv\"\nfile = \"{file}\"\n"
    );
    fs::write(dir.join("s.toml"), text).unwrap();
}

#[test]
fn a_typo_in_the_first_row_is_an_error_naming_file_row_and_column() {
    let t = tempfile::tempdir().unwrap();
    let cases: [(&[u8], &[&str]); 5] = [
        (b"0.0,0.1x\n0.1,0.2\n", &["u.csv, row 1, column 2: `0.1x` is not a number"]),
        (b"0.0x,0.1\n0.1,0.2\n", &["u.csv, row 1, column 1: `0.0x` is not a number"]),
        (b"# a comment\nt,u\n0.0,0.1\n1..0,0.2\n", &["u.csv, row 4, column 1: `1..0` is not a number"]),
        (b"t,u,v\n0.0,0.1,5\n", &["u.csv, row 1, column 3", "`v`, a third column", "two columns"]),
        (b"0.0,0.1,0.3\n", &["u.csv, row 1, column 3", "`0.3`, a third column"]),
    ];
    for (body, expected) in cases {
        scenario(t.path(), "u.csv", body);
        let o = hydroservo_in(t.path(), &["run", "s.toml", "--out", "o", "--quiet"]);
        let text = String::from_utf8_lossy(body);
        assert_eq!(o.status.code(), Some(2), "{text}: {}", stderr(&o));
        for e in expected {
            assert!(stderr(&o).contains(e), "{text}: no {e:?} in {}", stderr(&o));
        }
    }
}

#[test]
fn a_byte_order_mark_is_skipped_and_the_first_row_kept() {
    let t = tempfile::tempdir().unwrap();
    // Without a header: the first row (u = 0.5 at t = 0) must drive the
    // valve; dropped, the command would be -0.5 from the start.
    scenario(t.path(), "u.csv", b"\xef\xbb\xbf0.0,0.5\n1.0,-0.5\n");
    let o = hydroservo_in(t.path(), &["run", "s.toml", "--out", "o", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = read_csv(&t.path().join("o/trajectory.csv"));
    let u = header.iter().position(|h| h == "u1").unwrap_or_else(|| panic!("no u in {header:?}"));
    assert_eq!(rows[0][u], 0.5, "the first row was dropped");
    // A header after the mark is a header.
    scenario(t.path(), "h.csv", b"\xef\xbb\xbft,u\n0.0,0.5\n1.0,0.5\n");
    let o = hydroservo_in(t.path(), &["run", "s.toml", "--out", "o2", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
}
