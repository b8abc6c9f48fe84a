//! The built-in robots carry exactly the numbers of SPEC §2 (read from `tests/data/builtins.csv`,
//! transcribed from SPEC §2 independently of the embedded TOML files).

use cdpr::model::builtin;
use cdpr::Motion;

fn spec_rows() -> Vec<(String, usize, [f64; 3], [f64; 3])> {
    let text = include_str!("data/builtins.csv");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("robot") && !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let v: Vec<f64> = f[2..].iter().map(|s| s.trim().parse().unwrap()).collect();
            (
                f[0].to_string(),
                f[1].parse().unwrap(),
                [v[0], v[1], v[2]],
                [v[3], v[4], v[5]],
            )
        })
        .collect()
}

#[test]
fn geometry_matches_spec() {
    let rows = spec_rows();
    assert_eq!(rows.len(), 8 + 8 + 4 + 4);
    for (name, i, a, b) in rows {
        let r = builtin(&name).unwrap();
        assert_eq!(r.cables()[i].anchor_m.as_slice(), &a, "{name} anchor {i}");
        assert_eq!(
            r.cables()[i].attachment_m.as_slice(),
            &b,
            "{name} attachment {i}"
        );
    }
}

#[test]
fn platforms_and_cables_match_spec() {
    // (name, motion, cables, mass, inertia diag, diameter, tmin, tmax)
    let table = [
        (
            "tho8",
            Motion::Spatial6,
            8,
            80.0,
            [3.467, 3.467, 4.8],
            0.005,
            50.0,
            1000.0,
        ),
        (
            "large16",
            Motion::Spatial6,
            8,
            80.0,
            [13.333, 13.333, 13.333],
            0.006,
            50.0,
            2000.0,
        ),
        (
            "planar4",
            Motion::Planar3,
            4,
            5.0,
            [0.02, 0.02, 0.02],
            0.0015,
            10.0,
            500.0,
        ),
        (
            "camera4",
            Motion::Point3,
            4,
            5.0,
            [0.01, 0.01, 0.01],
            0.002,
            1.0,
            500.0,
        ),
    ];
    for (name, motion, m, mass, diag, d, tmin, tmax) in table {
        let r = builtin(name).unwrap();
        assert_eq!(r.motion(), motion);
        assert_eq!(r.cable_count(), m);
        assert_eq!(r.platform().mass_kg, mass);
        assert_eq!(r.platform().com_m.norm(), 0.0);
        if name != "camera4" {
            for (k, d) in diag.iter().enumerate() {
                assert_eq!(r.platform().inertia_kg_m2[(k, k)], *d);
            }
        }
        for c in r.cables() {
            assert_eq!(c.props.diameter_m, d);
            assert_eq!(c.props.tension_min_n, tmin);
            assert_eq!(c.props.tension_max_n, tmax);
            assert_eq!(c.props.linear_density_kg_per_m, 4000.0 * d * d);
            assert_eq!(c.props.youngs_modulus_pa, Some(100e9));
        }
    }
}
