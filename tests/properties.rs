//! Property tests (proptest): expressions print and parse back to the same value;
//! random planar chains compile and their Jacobians equal finite differences;
//! random configurations of the shipped models evaluate to finite values.

mod common;
use common::*;
use compound::description::expr::{BinOp, Expr, Func};
use proptest::prelude::*;

fn expr_strategy() -> impl Strategy<Value = Expr> {
    let leaf = prop_oneof![
        (-1.0e3..1.0e3f64).prop_map(Expr::Num),
        prop_oneof![Just("a"), Just("b"), Just("c_2")].prop_map(|n| Expr::Var(n.into(), 0)),
    ];
    leaf.prop_recursive(6, 48, 2, |inner| {
        prop_oneof![
            inner.clone().prop_map(|a| Expr::Neg(Box::new(a))),
            (
                prop_oneof![
                    Just(BinOp::Add),
                    Just(BinOp::Sub),
                    Just(BinOp::Mul),
                    Just(BinOp::Div),
                    Just(BinOp::Pow)
                ],
                inner.clone(),
                inner.clone()
            )
                .prop_map(|(o, a, b)| Expr::Bin(o, Box::new(a), Box::new(b))),
            (
                prop_oneof![
                    Just(Func::Sin),
                    Just(Func::Sqrt),
                    Just(Func::Abs),
                    Just(Func::Exp)
                ],
                inner.clone()
            )
                .prop_map(|(f, a)| Expr::Call(f, vec![a], 0)),
            (
                prop_oneof![Just(Func::Atan2), Just(Func::Min)],
                inner.clone(),
                inner
            )
                .prop_map(|(f, a, b)| Expr::Call(f, vec![a, b], 0)),
        ]
    })
}

fn lookup(n: &str) -> Option<f64> {
    match n {
        "a" => Some(1.25),
        "b" => Some(-0.75),
        "c_2" => Some(3.0),
        _ => None,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// parse ∘ print is the identity on values: the same result bit for bit, or
    /// the same error (a non-finite intermediate is an error either way).
    #[test]
    fn expressions_round_trip_through_text(e in expr_strategy()) {
        let text = e.to_string();
        let back = Expr::parse(&text).map_err(|err| TestCaseError::fail(format!("{text}: {err}")))?;
        match (e.eval(&lookup), back.eval(&lookup)) {
            (Ok(x), Ok(y)) => prop_assert_eq!(x.to_bits(), y.to_bits(), "{}", text),
            (Err(_), Err(_)) => {}
            (x, y) => prop_assert!(false, "{}: {:?} vs {:?}", text, x, y),
        }
    }

    /// No text makes the parser panic, and every value it returns is finite.
    #[test]
    fn arbitrary_text_parses_or_errs(s in "[-+*/^(), .0-9a-z_eE]{0,80}") {
        if let Ok(e) = Expr::parse(&s) {
            if let Ok(v) = e.eval(&lookup) {
                prop_assert!(v.is_finite());
            }
        }
    }

    /// A random planar serial chain (2–6 revolute links of random length and
    /// mass) compiles, and ∂s/∂q at a random q equals central differences.
    #[test]
    fn random_chains_have_jacobians_equal_to_finite_differences(
        links in prop::collection::vec((0.05..2.0f64, 0.1..50.0f64), 2..6),
        q in prop::collection::vec(-3.0..3.0f64, 6),
    ) {
        let n = links.len();
        let mut y = String::from("name: chain\ngravity: [0, -9.81, 0]\nbodies:\n");
        for (i, (l, m)) in links.iter().enumerate() {
            y.push_str(&format!("  - {{name: b{i}, mass: {m}, com: [{}, 0, 0], inertia: {{ixx: 0.01, iyy: 0.01, izz: 0.01}}, points: {{tip: [{l}, 0, 0]}}}}\n", l / 2.0));
        }
        y.push_str("joints:\n");
        for i in 0..n {
            let parent = if i == 0 { "ground".to_string() } else { format!("b{}", i - 1) };
            let origin = if i == 0 { String::new() } else { format!(", origin: {{xyz: [{}, 0, 0]}}", links[i - 1].0) };
            y.push_str(&format!("  - {{name: j{i}, type: revolute, parent: {parent}, child: b{i}{origin}, axis: [0, 0, 1], coordinate: q{i}}}\n"));
        }
        y.push_str(&format!("inputs: [{}]\n", (0..n).map(|i| format!("q{i}")).collect::<Vec<_>>().join(", ")));
        y.push_str(&format!("outputs:\n  - {{name: x, point: {{body: b{0}, point: tip}}, component: x}}\n  - {{name: y, point: {{body: b{0}, point: tip}}, component: y}}\n", n - 1));
        let m = compound::compile_str(&y, "chain.yaml").map_err(|e| TestCaseError::fail(e.to_string()))?;
        let q = &q[..n];
        let mut d = compound::Data::new(&m);
        d.update_jacobians(&m, q);
        let h = 1e-6;
        for j in 0..n {
            let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
            qp[j] += h;
            qm[j] -= h;
            let mut dp = compound::Data::new(&m);
            dp.update_values(&m, &qp);
            let mut dm = compound::Data::new(&m);
            dm.update_values(&m, &qm);
            for r in 0..2 {
                let fd = (dp.s[r] - dm.s[r]) / (2.0 * h);
                prop_assert!((d.s_q[(r, j)] - fd).abs() < 1e-7 * (1.0 + fd.abs()),
                    "s_q[{r},{j}] = {} vs {fd}", d.s_q[(r, j)]);
            }
        }
        // Closed form of the tip: x = Σ l_i cos(q_0 + … + q_i).
        let (mut th, mut x) = (0.0, 0.0);
        for (i, (l, _)) in links.iter().enumerate() {
            th += q[i];
            x += l * th.cos();
        }
        prop_assert!((d.s[0] - x).abs() < 1e-12 * (1.0 + x.abs()));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Random configurations of every shipped model evaluate to finite Φ, r, s
    /// and Jacobians (a NaN would surface as an error elsewhere only by luck).
    #[test]
    fn random_states_of_shipped_models_are_finite(seed in prop::collection::vec(-4.0..4.0f64, 16)) {
        for name in shipped_models() {
            let m = load(&name);
            let q: Vec<f64> = (0..m.nq()).map(|i| m.q_guess[i] + seed[i % seed.len()]).collect();
            let mut d = compound::Data::new(&m);
            d.update_jacobians(&m, &q);
            prop_assert!(d.phi.iter().chain(d.s.iter()).chain(d.r.iter()).all(|v| v.is_finite()), "{name}");
            prop_assert!(d.phi_q.iter().chain(d.s_q.iter()).all(|v| v.is_finite()), "{name}");
        }
    }
}
