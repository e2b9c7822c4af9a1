#![allow(missing_docs)]
use nalgebra::Vector3;
use wrenchwalk_cone::*;
use wrenchwalk_distance::*;
struct R(u64);
impl R { fn u(&mut self, lo: f64, hi: f64) -> f64 { self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407); lo + (hi-lo) * ((self.0 >> 11) as f64 / (1u64<<53) as f64) } }
fn main() {
    let mut r = R(1);
    let mut bad = 0;
    for case in 0..5000 {
        let m = 1 + (r.u(0.0, 16.0) as usize);
        let c: Vec<Contact> = (0..m).map(|_| {
            let tilt: f64 = r.u(0.0, 1.0); let az: f64 = r.u(0.0, 6.28);
            Contact::new(Vector3::new(r.u(-1.,1.), r.u(-1.,1.), r.u(-1.,1.)), Vector3::new(tilt.sin()*az.cos(), tilt.sin()*az.sin(), tilt.cos()), r.u(0.1,1.5)).unwrap()
        }).collect();
        let cone = WrenchCone::about_centroid(&c, FrictionModel::Exact).unwrap();
        let p = Wrench::from_fn(|_,_| r.u(-1.0, 1.0));
        let a = ZhengChew::default().project(&cone, &p);
        match a {
            Ok(a) => { let ch = a.certify(&cone, &p); if !ch.holds(1e-9) { bad += 1; if bad < 5 { println!("case {case} m {m} it {} {:?}", a.iterations, ch); } } }
            Err(e) => { bad += 1; println!("case {case} m {m} err {e}"); }
        }
    }
    println!("bad {bad}");
}
