//! Fuzz target: any bytes as an open-loop command signal's CSV file. The
//! reader must return rows or an error, never panic; rows it returns have
//! finite, strictly increasing times and commands in [-1, 1].

#![no_main]

use hydroservo_study::scenario::control::open_loop::parse_signal_csv;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok((t, u)) = parse_signal_csv(data, "fuzz.csv") {
        assert_eq!(t.len(), u.len());
        assert!(t.iter().all(|x| x.is_finite()), "a time not finite: {t:?}");
        assert!(t.windows(2).all(|w| w[0] < w[1]), "times not increasing: {t:?}");
        assert!(u.iter().all(|x| (-1.0..=1.0).contains(x)), "a command outside [-1, 1]: {u:?}");
    }
});
