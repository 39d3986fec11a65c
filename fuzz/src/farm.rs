//! Fuzz entry points for the files illum writes and reads back between runs: a path tracer's
//! part (`.illumpart`, illum-pathtrace, what `illum merge` reads) and a radiosity solution
//! (`.illumrad`, illum-radiosity, what `--radiosity-solution` reads).

use std::path::Path;

use illum_pathtrace::{Assembly, Part};
use illum_radiosity::Solution;

/// Decodes a part; a part that decodes encodes to bytes that decode to the same part, and it
/// assembles alone (to an image or to a clear error) without panicking.
pub fn illumpart(data: &[u8]) {
    let Ok(part) = Part::decode(data) else { return };
    let mut bytes = Vec::new();
    part.encode(&mut bytes).expect("encoding into memory cannot fail");
    let again = Part::decode(&bytes[..]).expect("a part's own encoding decodes");
    assert_eq!(again, part);
    let mut assembly = Assembly::new();
    if assembly.add("fuzz.illumpart", &part).is_ok() {
        let _ = assembly.finish();
    }
}

/// Decodes a radiosity solution; one that decodes writes bytes that decode to the same bytes.
pub fn radiosity_solution(data: &[u8]) {
    let name = Path::new("fuzz.illumrad");
    let Ok(solution) = Solution::from_bytes(data, name) else { return };
    let bytes = solution.to_bytes();
    let again = Solution::from_bytes(&bytes, name).expect("a solution's own bytes decode");
    assert_eq!(again.to_bytes(), bytes);
}
