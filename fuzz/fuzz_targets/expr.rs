//! Expressions: parse, evaluate with two known names, and check that printing
//! nothing panics; a parsed expression's value is finite or an error.
#![no_main]
use compound::description::expr::Expr;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(e) = Expr::parse(text) {
            let lookup = |n: &str| match n {
                "a" => Some(2.0),
                "b" => Some(-0.5),
                _ => None,
            };
            if let Ok(v) = e.eval(&lookup) {
                assert!(v.is_finite(), "eval returned {v} without an error");
            }
        }
    }
});
