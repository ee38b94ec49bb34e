//! Numeric builtins: trigonometry in degrees (OpenSCAD's `degree_trig.cc`: exact at
//! multiples of 30° and 45°, inverse functions snapped to whole degrees when that is
//! exact), `log`, `min`/`max`, `norm`, `cross`, and `rands` with 2021.01's random stream.

use super::Call;
use crate::lang::ast::BinaryOp;
use crate::lang::value::{self, Value};
use std::cell::RefCell;

// OpenSCAD's constants, as written in `degree_trig.h` (the compiler rounds them).
#[allow(clippy::excessive_precision)]
const SQRT3: f64 = 1.732_050_807_568_877_193_18;
#[allow(clippy::excessive_precision)]
const SQRT3_4: f64 = 0.866_025_403_784_438_596_59;
#[allow(clippy::excessive_precision)]
const SQRT1_3: f64 = 0.577_350_269_189_625_731_06;
const SQRT1_2: f64 = std::f64::consts::FRAC_1_SQRT_2;
#[allow(clippy::excessive_precision)]
const RAD2DEG: f64 = 57.295_779_513_082_320_876_7;
#[allow(clippy::excessive_precision)]
const DEG2RAD: f64 = 0.017_453_292_519_943_295_769;
/// Past this the reduction modulo 360 has no precision left: the result is NaN.
const TRIG_HUGE: f64 = (1u64 << 26) as f64 * 360.0 * (1u64 << 26) as f64;

fn deg2rad(x: f64) -> f64 {
    x * DEG2RAD
}

fn rad2deg(x: f64) -> f64 {
    x * RAD2DEG
}

/// `x` reduced into [0, 360), or None when it is too large (or NaN/inf: they fall
/// through and come out NaN).
fn reduce_360(x: f64) -> Option<f64> {
    if (0.0..360.0).contains(&x) {
        Some(x)
    } else if x < TRIG_HUGE && x > -TRIG_HUGE {
        Some(x - 360.0 * (x / 360.0).floor())
    } else if x.is_nan() {
        Some(x)
    } else {
        None
    }
}

/// sin of an angle in degrees; exact at multiples of 30° and 45°.
pub fn sin_degrees(x: f64) -> f64 {
    let Some(mut x) = reduce_360(x) else {
        return f64::NAN;
    };
    let oppose = x >= 180.0;
    if oppose {
        x -= 180.0;
    }
    if x > 90.0 {
        x = 180.0 - x;
    }
    let s = if x < 45.0 {
        if x == 30.0 { 0.5 } else { deg2rad(x).sin() }
    } else if x == 45.0 {
        SQRT1_2
    } else if x == 60.0 {
        SQRT3_4
    } else {
        deg2rad(90.0 - x).cos()
    };
    if oppose { -s } else { s }
}

/// cos of an angle in degrees; exact at multiples of 30° and 45°.
pub fn cos_degrees(x: f64) -> f64 {
    let Some(mut x) = reduce_360(x) else {
        return f64::NAN;
    };
    let mut oppose = x >= 180.0;
    if oppose {
        x -= 180.0;
    }
    if x > 90.0 {
        x = 180.0 - x;
        oppose = !oppose;
    }
    let c = if x > 45.0 {
        if x == 60.0 {
            0.5
        } else {
            deg2rad(90.0 - x).sin()
        }
    } else if x == 45.0 {
        SQRT1_2
    } else if x == 30.0 {
        SQRT3_4
    } else {
        deg2rad(x).cos()
    };
    if oppose { -c } else { c }
}

/// tan of an angle in degrees; exact at multiples of 30° and 45°, ±inf at 90° + k·180°.
pub fn tan_degrees(x: f64) -> f64 {
    // C++ `int cycles = floor(x / 180)` (x86-64: out of range gives INT_MIN).
    let f = (x / 180.0).floor();
    let cycles = if (-2_147_483_648.0..2_147_483_648.0).contains(&f) {
        f as i32
    } else {
        i32::MIN
    };
    let mut x = x;
    if (0.0..180.0).contains(&x) {
    } else if x < TRIG_HUGE && x > -TRIG_HUGE {
        x -= 180.0 * cycles as f64;
    } else if !x.is_nan() {
        return f64::NAN;
    }
    let even = cycles % 2 == 0;
    let oppose = x > 90.0;
    if oppose {
        x = 180.0 - x;
    }
    let t = if x == 0.0 {
        if even { 0.0 } else { -0.0 }
    } else if x == 30.0 {
        SQRT1_3
    } else if x == 45.0 {
        1.0
    } else if x == 60.0 {
        SQRT3
    } else if x == 90.0 {
        if even {
            f64::INFINITY
        } else {
            f64::NEG_INFINITY
        }
    } else {
        deg2rad(x).tan()
    };
    if oppose { -t } else { t }
}

/// asin in degrees, snapped to a whole degree when its sine is exactly `x`.
pub fn asin_degrees(x: f64) -> f64 {
    let degs = rad2deg(x.asin());
    let whole = degs.round();
    if sin_degrees(whole) == x { whole } else { degs }
}

/// acos in degrees, snapped to a whole degree when its cosine is exactly `x`.
pub fn acos_degrees(x: f64) -> f64 {
    let degs = rad2deg(x.acos());
    let whole = degs.round();
    if cos_degrees(whole) == x { whole } else { degs }
}

/// atan in degrees, snapped to a whole degree when its tangent is exactly `x`.
pub fn atan_degrees(x: f64) -> f64 {
    let degs = rad2deg(x.atan());
    let whole = degs.round();
    if tan_degrees(whole) == x { whole } else { degs }
}

/// atan2 in degrees, snapped to a whole degree within 3e-14.
pub fn atan2_degrees(y: f64, x: f64) -> f64 {
    let degs = rad2deg(y.atan2(x));
    let whole = degs.round();
    if (degs - whole).abs() < 3.0e-14 {
        whole
    } else {
        degs
    }
}

/// `log(x)` is log10 (as `ln(x) / ln(10)`), `log(b, x)` is log base b of x.
pub(super) fn log(cx: &mut Call) -> Value {
    match cx.args {
        [Value::Number(y)] => Value::Number(y.ln() / 10f64.ln()),
        [Value::Number(b), Value::Number(y)] => Value::Number(y.ln() / b.ln()),
        [_] | [_, _] => cx.convert_warning(),
        _ => cx.count_warning(),
    }
}

fn less(a: &Value, b: &Value) -> bool {
    value::binary(BinaryOp::Lt, a, b).0.to_bool()
}

/// `min`/`max`: several numbers, or one non-empty vector (of anything, ordered by `<`).
pub(super) fn min_max(cx: &mut Call, max: bool) -> Value {
    match cx.args {
        [] => cx.count_warning(),
        [Value::Vector(v)] if !v.is_empty() => {
            // std::min_element / std::max_element with `<`: the first of equals wins.
            let mut best = &v[0];
            for e in &v[1..] {
                let better = if max { less(best, e) } else { less(e, best) };
                if better {
                    best = e;
                }
            }
            best.clone()
        }
        [Value::Number(first), rest @ ..] => {
            let mut val = *first;
            for v in rest {
                let Value::Number(x) = v else {
                    return cx.convert_warning();
                };
                if (max && *x > val) || (!max && *x < val) {
                    val = *x;
                }
            }
            Value::Number(val)
        }
        _ => cx.convert_warning(),
    }
}

/// `norm(v)`: the Euclidean norm of a vector of numbers.
pub(super) fn norm(cx: &mut Call) -> Value {
    match cx.args {
        [Value::Vector(v)] => {
            let mut sum = 0.0;
            for e in v.iter() {
                let Value::Number(x) = e else {
                    return cx.warn("Incorrect arguments to norm()");
                };
                sum += x * x;
            }
            Value::Number(sum.sqrt())
        }
        [_] => Value::Undef,
        _ => cx.count_warning(),
    }
}

/// `cross(a, b)`: vec3 × vec3 is a vec3; vec2 × vec2 is the scalar z.
pub(super) fn cross(cx: &mut Call) -> Value {
    let [a, b] = cx.args else {
        return cx.warn("Invalid number of parameters for cross()");
    };
    let (Value::Vector(a), Value::Vector(b)) = (a, b) else {
        return cx.warn("Invalid type of parameters for cross()");
    };
    if a.len() == 2 && b.len() == 2 {
        return Value::Number(a[0].to_f64() * b[1].to_f64() - a[1].to_f64() * b[0].to_f64());
    }
    if a.len() != 3 || b.len() != 3 {
        return cx.warn("Invalid vector size of parameter for cross()");
    }
    let mut p = [0.0; 3];
    let mut q = [0.0; 3];
    for k in 0..3 {
        let (Value::Number(x), Value::Number(y)) = (&a[k], &b[k]) else {
            return cx.warn("Invalid value in parameter vector for cross()");
        };
        if x.is_nan() || y.is_nan() {
            return cx.warn("Invalid value (NaN) in parameter vector for cross()");
        }
        if x.is_infinite() || y.is_infinite() {
            return cx.warn("Invalid value (INF) in parameter vector for cross()");
        }
        (p[k], q[k]) = (*x, *y);
    }
    Value::vector(vec![
        Value::Number(p[1] * q[2] - p[2] * q[1]),
        Value::Number(p[2] * q[0] - p[0] * q[2]),
        Value::Number(p[0] * q[1] - p[1] * q[0]),
    ])
}

/// The most values one `rands` call makes (OpenSCAD has no limit; this one keeps a
/// mistyped count from exhausting memory).
pub const RANDS_MAX: usize = 10_000_000;

/// `rands(min, max, n[, seed])`: `n` uniform numbers in [min, max) from the stream
/// 2021.01 draws them from (one `std::mt19937`, reseeded by each call with a seed and
/// continued by calls without one; `std::uniform_real_distribution` as libstdc++).
pub(super) fn rands(cx: &mut Call) -> Value {
    if !(3..=4).contains(&cx.n()) {
        return cx.count_warning();
    }
    let Value::Number(mut lo) = *cx.args[0] else {
        return Value::Undef;
    };
    if !lo.is_finite() {
        cx.warn("rands() range min cannot be infinite");
        lo = -f64::MAX / 2.0;
        cx.warn(format!("resetting to {lo:.6}"));
    }
    let Value::Number(mut hi) = *cx.args[1] else {
        return Value::Undef;
    };
    if !hi.is_finite() {
        cx.warn("rands() range max cannot be infinite");
        hi = f64::MAX / 2.0;
        cx.warn(format!("resetting to {hi:.6}"));
    }
    if hi < lo {
        std::mem::swap(&mut lo, &mut hi);
    }
    let Value::Number(count) = *cx.args[2] else {
        return Value::Undef;
    };
    let mut count = count.abs();
    if !count.is_finite() {
        cx.warn("rands() cannot create an infinite number of results");
        cx.warn("resetting number of results to 1");
        count = 1.0;
    }
    if count >= RANDS_MAX as f64 {
        return cx.warn(format!(
            "rands() cannot create more than {RANDS_MAX} results"
        ));
    }
    let count = count as usize;
    let seed = match cx.args.get(3) {
        Some(Value::Number(s)) => Some(hash_floating_point(*s) as u32),
        Some(_) => return Value::Undef,
        None => None,
    };
    RNG.with(|rng| {
        let mut rng = rng.borrow_mut();
        let rng = rng.get_or_insert_with(|| Mt19937::new(time_seed()));
        if let Some(s) = seed {
            *rng = Mt19937::new(s);
        }
        let items = (0..count)
            .map(|_| {
                Value::Number(if lo >= hi {
                    lo
                } else {
                    rng.canonical() * (hi - lo) + lo
                })
            })
            .collect();
        Value::vector(items)
    })
}

thread_local! {
    /// 2021.01's one generator, shared by every `rands` call.
    static RNG: RefCell<Option<Mt19937>> = const { RefCell::new(None) };
}

/// `std::time(nullptr) + getpid()`, as 2021.01 seeds its generator.
fn time_seed() -> u32 {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    secs.wrapping_add(u64::from(std::process::id())) as u32
}

/// The 32-bit Mersenne Twister (`std::mt19937`).
pub struct Mt19937 {
    state: [u32; 624],
    index: usize,
}

impl Mt19937 {
    pub fn new(seed: u32) -> Mt19937 {
        let mut state = [0u32; 624];
        state[0] = seed;
        for i in 1..624 {
            let prev = state[i - 1];
            state[i] = 1_812_433_253u32
                .wrapping_mul(prev ^ (prev >> 30))
                .wrapping_add(i as u32);
        }
        Mt19937 { state, index: 624 }
    }

    pub fn next_u32(&mut self) -> u32 {
        if self.index >= 624 {
            for i in 0..624 {
                let y = (self.state[i] & 0x8000_0000) | (self.state[(i + 1) % 624] & 0x7fff_ffff);
                let mut v = self.state[(i + 397) % 624] ^ (y >> 1);
                if y & 1 != 0 {
                    v ^= 0x9908_b0df;
                }
                self.state[i] = v;
            }
            self.index = 0;
        }
        let mut y = self.state[self.index];
        self.index += 1;
        y ^= y >> 11;
        y ^= (y << 7) & 0x9d2c_5680;
        y ^= (y << 15) & 0xefc6_0000;
        y ^ (y >> 18)
    }

    /// libstdc++'s `std::generate_canonical<double, 53>`: two draws, low word first.
    pub fn canonical(&mut self) -> f64 {
        let r = 4_294_967_296.0;
        let mut sum = f64::from(self.next_u32());
        sum += f64::from(self.next_u32()) * r;
        let ret = sum / (r * r);
        if ret >= 1.0 { 1.0f64.next_down() } else { ret }
    }
}

/// OpenSCAD's `hash_floating_point` (Python's numeric hash modulo 2^31 − 1), which turns
/// a `rands` seed into the generator's 32-bit seed.
pub fn hash_floating_point(v: f64) -> i32 {
    const BITS: u32 = 31;
    const MODULUS: u32 = (1 << BITS) - 1;
    if !v.is_finite() {
        return if v.is_nan() {
            0
        } else if v > 0.0 {
            314_159
        } else {
            -314_159
        };
    }
    let (mut m, mut e) = frexp(v);
    let negative = m < 0.0;
    if negative {
        m = -m;
    }
    let mut x: u32 = 0;
    while m != 0.0 {
        x = ((x << 28) & MODULUS) | (x >> (BITS - 28));
        m *= 268_435_456.0;
        e -= 28;
        let y = m as u32;
        m -= f64::from(y);
        x += y;
        if x >= MODULUS {
            x -= MODULUS;
        }
    }
    let e = if e >= 0 {
        e as u32 % BITS
    } else {
        BITS - 1 - ((-1 - e) as u32 % BITS)
    };
    x = ((x << e) & MODULUS) | (x >> (BITS - e));
    if negative {
        x = x.wrapping_neg();
    }
    x as i32
}

/// C's `frexp`: `v = m · 2^e` with 0.5 ≤ |m| < 1 (v finite; 0 gives (0, 0)).
fn frexp(v: f64) -> (f64, i32) {
    if v == 0.0 {
        return (v, 0);
    }
    let (v, bias) = if v.abs() < f64::MIN_POSITIVE {
        (v * 2f64.powi(54), -54)
    } else {
        (v, 0)
    };
    let bits = v.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i32 - 1022;
    let m = f64::from_bits((bits & !(0x7ff << 52)) | (1022 << 52));
    (m, exp + bias)
}
