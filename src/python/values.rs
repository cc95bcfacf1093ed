//! Small value types seen from Python: `Vector3`, `Vector2`, `Quaternion` (minieigen-like),
//! and the conversions that accept plain tuples, lists and numpy arrays.

use pyo3::exceptions::{PyIndexError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};

/// Extract `N` floats from a vector object or any sequence; `what` names the argument.
pub fn extract_arr<const N: usize>(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<[f64; N]> {
    if N == 3 {
        if let Ok(v) = obj.cast::<Vector3>() {
            let v = v.borrow();
            let mut r = [0.0; N];
            r.copy_from_slice(&v.v[..N]);
            return check_finite_arr(r, what);
        }
    }
    if N == 2 {
        if let Ok(v) = obj.cast::<Vector2>() {
            let v = v.borrow();
            let mut r = [0.0; N];
            r.copy_from_slice(&v.v[..N]);
            return check_finite_arr(r, what);
        }
    }
    let seq: Vec<f64> = match obj.extract::<Vec<f64>>() {
        Ok(s) => s,
        Err(_) => {
            // numpy arrays and other iterables
            let mut out = Vec::new();
            let it = obj.try_iter().map_err(|_| {
                PyTypeError::new_err(format!("{what}: expected a sequence of {N} numbers, got {}", type_name(obj)))
            })?;
            for x in it {
                out.push(x?.extract::<f64>().map_err(|_| {
                    PyTypeError::new_err(format!("{what}: expected a sequence of {N} numbers, got {}", type_name(obj)))
                })?);
            }
            out
        }
    };
    if seq.len() != N {
        return Err(PyValueError::new_err(format!("{what}: expected {N} components, got {}", seq.len())));
    }
    let mut r = [0.0; N];
    r.copy_from_slice(&seq);
    check_finite_arr(r, what)
}

fn check_finite_arr<const N: usize>(r: [f64; N], what: &str) -> PyResult<[f64; N]> {
    if r.iter().all(|x| x.is_finite()) {
        Ok(r)
    } else {
        Err(PyValueError::new_err(format!("{what}: components must be finite numbers (got {r:?})")))
    }
}

/// A finite float argument.
pub fn finite(x: f64, what: &str) -> PyResult<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(PyValueError::new_err(format!("{what} = {x} is out of range: must be a finite number")))
    }
}

/// Python type name of an object (for messages).
pub fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into())
}

macro_rules! vector_class {
    ($name:ident, $pyname:literal, $n:expr, [$($comp:ident = $i:expr),*], { $($extra:tt)* }) => {
        /// A small fixed-size vector (minieigen-compatible subset).
        #[pyclass(name = $pyname, module = "sudodem._core", from_py_object, sequence)]
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct $name {
            /// Components.
            pub v: [f64; $n],
        }

        impl $name {
            /// From an array.
            pub fn from_arr(v: [f64; $n]) -> Self {
                $name { v }
            }
        }

        #[pymethods]
        impl $name {
            #[new]
            #[pyo3(signature = (*args))]
            fn py_new(args: &Bound<'_, PyTuple>) -> PyResult<Self> {
                match args.len() {
                    0 => Ok($name { v: [0.0; $n] }),
                    1 => Ok($name { v: extract_arr::<$n>(&args.get_item(0)?, $pyname)? }),
                    $n => {
                        let mut v = [0.0; $n];
                        for i in 0..$n {
                            v[i] = args.get_item(i)?.extract::<f64>()?;
                        }
                        Ok($name { v })
                    }
                    k => Err(PyTypeError::new_err(format!("{}() takes 0, 1 or {} arguments ({} given)", $pyname, $n, k))),
                }
            }
            $(
                #[getter]
                fn $comp(&self) -> f64 { self.v[$i] }
            )*
            fn __len__(&self) -> usize { $n }
            fn __getitem__(&self, i: isize) -> PyResult<f64> {
                let k = if i < 0 { i + $n } else { i };
                if (0..$n).contains(&k) { Ok(self.v[k as usize]) } else { Err(PyIndexError::new_err("index out of range")) }
            }
            fn __setitem__(&mut self, i: isize, x: f64) -> PyResult<()> {
                let k = if i < 0 { i + $n } else { i };
                if (0..$n).contains(&k) { self.v[k as usize] = x; Ok(()) } else { Err(PyIndexError::new_err("index out of range")) }
            }
            fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
                Ok(PyList::new(py, self.v)?.into_any().try_iter()?.into_any())
            }
            fn __repr__(&self) -> String {
                let parts: Vec<String> = self.v.iter().map(|x| format!("{}", x)).collect();
                format!("{}({})", $pyname, parts.join(","))
            }
            fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
                extract_arr::<$n>(other, "other").map(|o| o == self.v).unwrap_or(false)
            }
            fn __ne__(&self, other: &Bound<'_, PyAny>) -> bool { !self.__eq__(other) }
            fn __add__(&self, o: &Bound<'_, PyAny>) -> PyResult<Self> {
                let o = extract_arr::<$n>(o, "operand")?;
                let mut v = self.v; for i in 0..$n { v[i] += o[i]; } Ok($name { v })
            }
            fn __radd__(&self, o: &Bound<'_, PyAny>) -> PyResult<Self> { self.__add__(o) }
            fn __sub__(&self, o: &Bound<'_, PyAny>) -> PyResult<Self> {
                let o = extract_arr::<$n>(o, "operand")?;
                let mut v = self.v; for i in 0..$n { v[i] -= o[i]; } Ok($name { v })
            }
            fn __rsub__(&self, o: &Bound<'_, PyAny>) -> PyResult<Self> {
                let o = extract_arr::<$n>(o, "operand")?;
                let mut v = o; for i in 0..$n { v[i] -= self.v[i]; } Ok($name { v })
            }
            fn __mul__(&self, s: f64) -> Self { let mut v = self.v; for x in v.iter_mut() { *x *= s; } $name { v } }
            fn __rmul__(&self, s: f64) -> Self { self.__mul__(s) }
            fn __truediv__(&self, s: f64) -> Self { self.__mul__(1.0 / s) }
            fn __neg__(&self) -> Self { self.__mul__(-1.0) }
            /// Euclidean norm.
            fn norm(&self) -> f64 { self.v.iter().map(|x| x * x).sum::<f64>().sqrt() }
            /// Squared Euclidean norm.
            #[pyo3(name = "squaredNorm")]
            fn squared_norm(&self) -> f64 { self.v.iter().map(|x| x * x).sum::<f64>() }
            /// Unit vector of the same direction.
            fn normalized(&self) -> Self { let n = self.norm(); self.__mul__(1.0 / n) }
            /// Normalise in place.
            fn normalize(&mut self) { let n = self.norm(); for x in self.v.iter_mut() { *x /= n; } }
            /// Scalar product.
            fn dot(&self, o: &Bound<'_, PyAny>) -> PyResult<f64> {
                let o = extract_arr::<$n>(o, "other")?;
                Ok((0..$n).map(|i| self.v[i] * o[i]).sum())
            }
            /// Largest component.
            #[pyo3(name = "maxCoeff")]
            fn max_coeff(&self) -> f64 { self.v.iter().cloned().fold(f64::NEG_INFINITY, f64::max) }
            /// Smallest component.
            #[pyo3(name = "minCoeff")]
            fn min_coeff(&self) -> f64 { self.v.iter().cloned().fold(f64::INFINITY, f64::min) }
            /// Sum of components.
            fn sum(&self) -> f64 { self.v.iter().sum() }
            /// Components as a list.
            fn tolist(&self) -> Vec<f64> { self.v.to_vec() }
            /// numpy conversion (`numpy.array(v)` gives a float array).
            #[pyo3(signature = (dtype = None, copy = None))]
            fn __array__<'py>(&self, py: Python<'py>, dtype: Option<Bound<'py, PyAny>>, copy: Option<bool>) -> PyResult<Bound<'py, PyAny>> {
                let _ = copy;
                let a = numpy::PyArray1::from_slice(py, &self.v).into_any();
                match dtype {
                    Some(d) => a.call_method1("astype", (d,)),
                    None => Ok(a),
                }
            }
            fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (Vec<f64>,))> {
                Ok((py.get_type::<$name>().into_any(), (self.v.to_vec(),)))
            }
            /// The zero vector.
            #[classattr]
            #[allow(non_snake_case)]
            fn Zero() -> Self { $name { v: [0.0; $n] } }
            /// The vector of ones.
            #[classattr]
            #[allow(non_snake_case)]
            fn Ones() -> Self { $name { v: [1.0; $n] } }
            /// Unit vector along x.
            #[classattr]
            #[allow(non_snake_case)]
            fn UnitX() -> Self { let mut v = [0.0; $n]; v[0] = 1.0; $name { v } }
            /// Unit vector along y.
            #[classattr]
            #[allow(non_snake_case)]
            fn UnitY() -> Self { let mut v = [0.0; $n]; v[1] = 1.0; $name { v } }
            $($extra)*
        }
    };
}

vector_class!(Vector3, "Vector3", 3, [x = 0, y = 1, z = 2], {
    /// Vector product.
    fn cross(&self, o: &Bound<'_, PyAny>) -> PyResult<Self> {
        let o = extract_arr::<3>(o, "other")?;
        let a = self.v;
        Ok(Vector3 { v: [a[1] * o[2] - a[2] * o[1], a[2] * o[0] - a[0] * o[2], a[0] * o[1] - a[1] * o[0]] })
    }
    /// Unit vector along z.
    #[classattr]
    #[allow(non_snake_case)]
    fn UnitZ() -> Self {
        Vector3 { v: [0.0, 0.0, 1.0] }
    }
});
vector_class!(Vector2, "Vector2", 2, [x = 0, y = 1], {});

/// A rotation quaternion (w, x, y, z); `Quaternion(axis, angle)` builds one from axis–angle.
#[pyclass(name = "Quaternion", module = "sudodem._core", from_py_object)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quaternion {
    /// The unit quaternion.
    pub q: nalgebra::UnitQuaternion<f64>,
}

/// Extract a rotation from a Quaternion or a (w, x, y, z) sequence.
pub fn extract_quat(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<nalgebra::UnitQuaternion<f64>> {
    if let Ok(q) = obj.cast::<Quaternion>() {
        return Ok(q.borrow().q);
    }
    let a = extract_arr::<4>(obj, what)?;
    let q = nalgebra::Quaternion::new(a[0], a[1], a[2], a[3]);
    if q.norm() == 0.0 {
        return Err(PyValueError::new_err(format!("{what}: a zero quaternion is not a rotation")));
    }
    Ok(nalgebra::UnitQuaternion::from_quaternion(q))
}

#[pymethods]
impl Quaternion {
    #[new]
    #[pyo3(signature = (*args))]
    fn py_new(args: &Bound<'_, PyTuple>) -> PyResult<Self> {
        match args.len() {
            0 => Ok(Quaternion { q: nalgebra::UnitQuaternion::identity() }),
            1 => Ok(Quaternion { q: extract_quat(&args.get_item(0)?, "Quaternion")? }),
            2 => {
                let axis = extract_arr::<3>(&args.get_item(0)?, "axis")?;
                let angle: f64 = args.get_item(1)?.extract()?;
                let ax = nalgebra::Vector3::from(axis);
                if ax.norm() == 0.0 {
                    return Ok(Quaternion { q: nalgebra::UnitQuaternion::identity() });
                }
                Ok(Quaternion {
                    q: nalgebra::UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(ax), angle),
                })
            }
            4 => {
                let mut a = [0.0; 4];
                for (i, x) in a.iter_mut().enumerate() {
                    *x = args.get_item(i)?.extract()?;
                }
                Ok(Quaternion { q: extract_quat(PyTuple::new(args.py(), a)?.as_any(), "Quaternion")? })
            }
            k => Err(PyTypeError::new_err(format!(
                "Quaternion() takes 0, 1, 2 (axis, angle) or 4 (w, x, y, z) arguments ({k} given)"
            ))),
        }
    }
    #[getter]
    fn w(&self) -> f64 {
        self.q.w
    }
    #[getter]
    fn x(&self) -> f64 {
        self.q.i
    }
    #[getter]
    fn y(&self) -> f64 {
        self.q.j
    }
    #[getter]
    fn z(&self) -> f64 {
        self.q.k
    }
    /// Components in Eigen's storage order (x, y, z, w).
    fn __getitem__(&self, i: isize) -> PyResult<f64> {
        let c = [self.q.i, self.q.j, self.q.k, self.q.w];
        let k = if i < 0 { i + 4 } else { i };
        if (0..4).contains(&k) {
            Ok(c[k as usize])
        } else {
            Err(PyIndexError::new_err("index out of range"))
        }
    }
    fn __len__(&self) -> usize {
        4
    }
    /// (axis, angle) of the rotation.
    #[pyo3(name = "toAxisAngle")]
    fn to_axis_angle(&self) -> (Vector3, f64) {
        match self.q.axis_angle() {
            Some((ax, ang)) => (Vector3 { v: [ax.x, ax.y, ax.z] }, ang),
            None => (Vector3 { v: [1.0, 0.0, 0.0] }, 0.0),
        }
    }
    /// The inverse rotation.
    fn conjugate(&self) -> Self {
        Quaternion { q: self.q.inverse() }
    }
    /// The inverse rotation.
    fn inverse(&self) -> Self {
        self.conjugate()
    }
    /// Itself (already normalised).
    fn normalized(&self) -> Self {
        *self
    }
    /// Norm (1).
    fn norm(&self) -> f64 {
        self.q.norm()
    }
    /// Rotation matrix as a 3×3 nested list.
    #[pyo3(name = "toRotationMatrix")]
    fn to_rotation_matrix(&self) -> Vec<Vec<f64>> {
        let m = self.q.to_rotation_matrix();
        (0..3).map(|i| (0..3).map(|j| m[(i, j)]).collect()).collect()
    }
    fn __mul__<'py>(&self, py: Python<'py>, o: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        if let Ok(q) = o.cast::<Quaternion>() {
            return Ok(Bound::new(py, Quaternion { q: self.q * q.borrow().q })?.into_any());
        }
        let v = extract_arr::<3>(o, "operand")?;
        let r = self.q * nalgebra::Vector3::from(v);
        Ok(Bound::new(py, Vector3 { v: [r.x, r.y, r.z] })?.into_any())
    }
    fn __eq__(&self, o: &Bound<'_, PyAny>) -> bool {
        o.cast::<Quaternion>().map(|q| q.borrow().q == self.q).unwrap_or(false)
    }
    fn __repr__(&self) -> String {
        if !self.q.coords.iter().all(|x| x.is_finite()) {
            return format!("Quaternion(w={}, x={}, y={}, z={})", self.q.w, self.q.i, self.q.j, self.q.k);
        }
        let (ax, ang) = self.to_axis_angle();
        format!("Quaternion(({},{},{}),{})", ax.v[0], ax.v[1], ax.v[2], ang)
    }
    /// The identity rotation.
    #[classattr]
    #[allow(non_snake_case)]
    fn Identity() -> Self {
        Quaternion { q: nalgebra::UnitQuaternion::identity() }
    }
}
