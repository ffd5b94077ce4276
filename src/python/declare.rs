//! Bindings declared once: the [`robot_methods!`] macro turns one declaration per operation into
//! the Python method (argument conversion, the `guard` call, `out=`, single call or batch of
//! rows, the docstring) and the operation's entry in `python/denavit/_core.pyi`
//! ([`StubEntry`], listed by `_core.__stub_entries__()` and checked against the committed stub by
//! `tests/python/test_stubs.py`, which also rewrites the generated sections with `--write`).
//!
//! Two forms of declaration:
//!
//! - a joint-space operation, the common case: its inputs (each `(dof,)` or `(N, dof)`), the
//!   shape of one row's result in terms of the robot's `dof`, and the kernel that writes one
//!   row; `array` operations take `out=` and return arrays, `scalar` ones return a float (or
//!   `(N,)` for batches):
//!
//!   ```ignore
//!   /// Joint-space mass matrix D(q), (dof, dof) or (N, dof, dof).
//!   array fn mass_matrix(q) -> |n| [n, n];
//!   kernel |m, d, ins, out| {
//!       crba::crba_unchecked(m, d, ins[0]);
//!       convert::write_row_major(&d.mass_matrix, out);
//!       Ok(())
//!   }
//!   ```
//!
//!   ```ignore
//!   /// Potential energy V(q), J: a float, or (N,) for batches.
//!   scalar fn potential_energy(q);
//!   kernel |m, d, ins| lagrange::potential_energy(m, d, ins[0])?;
//!   ```
//!
//! - any other method: the Python signature for the stub (after any `@staticmethod`-style
//!   decorators of the stub), then the method as pyo3 wants it (attributes, parameters); the
//!   macro wraps its body in `guard`:
//!
//!   ```ignore
//!   /// Docstring.
//!   stub "(self, q: ArrayLike, frame: Optional[str] = None) -> FloatArray";
//!   #[pyo3(signature = (q, frame=None))]
//!   fn name<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, frame: Option<&str>)
//!       -> PyResult<Bound<'py, PyAny>> { ... }
//!   ```
//!
//! Each declaration becomes its own `#[pymethods]` block (pyo3's `multiple-pymethods`), so a
//! file's declarations can sit in one `robot_methods!` call with hand-written helpers around it.
//! The module using the macro imports `guard`, `PyRobot`, `Model`, `Data` and pyo3's prelude.

/// One method's entry in the generated part of `_core.pyi`.
pub struct StubEntry {
    /// The Python class (`"Robot"`).
    pub class: &'static str,
    /// The generated section of the stub it belongs to (one per binding file).
    pub section: &'static str,
    pub name: &'static str,
    /// Decorator lines (`"@staticmethod\n"`), or empty.
    pub decorators: &'static str,
    /// Everything after the name up to the colon: `"(self, q: ArrayLike) -> FloatArray"`.
    pub signature: &'static str,
    /// The docstring: the Rust doc comment's lines, each with its leading space.
    pub doc: &'static str,
}

/// Declare `Robot` methods once (see the module documentation). Produces one `#[pymethods]`
/// block per declaration and `const STUBS: &[StubEntry]` for the file's section of the stub.
macro_rules! robot_methods {
    (section $section:literal; $($rest:tt)*) => {
        robot_methods!(@munch $section [] $($rest)*);
    };

    (@munch $section:literal [$($entries:expr,)*]) => {
        /// This file's entries of the generated `.pyi` (see `python::declare`).
        pub(super) const STUBS: &[$crate::python::declare::StubEntry] = &[$($entries,)*];
    };

    // a joint-space operation declared once in `algorithm::batch` (`row_ops!`): its inputs,
    // shape, kernel and doc come from there (through `with_row_op!`)
    (@munch $section:literal [$($entries:expr,)*]
        array fn $name:ident = batch::$op:ident;
        $($rest:tt)*
    ) => {
        $crate::algorithm::batch::with_row_op!($op, $crate::python::declare::robot_methods, {
            @row_op array $section [$($entries,)*] $name $op { $($rest)* }
        });
    };
    (@munch $section:literal [$($entries:expr,)*]
        scalar fn $name:ident = batch::$op:ident;
        $($rest:tt)*
    ) => {
        $crate::algorithm::batch::with_row_op!($op, $crate::python::declare::robot_methods, {
            @row_op scalar $section [$($entries,)*] $name $op { $($rest)* }
        });
    };
    (@row_op array $section:literal [$($entries:expr,)*] $name:ident $op:ident { $($rest:tt)* }
        [$($arg:ident),+] [$(#[doc = $doc:literal])*]
    ) => {
        #[pyo3::pymethods]
        impl PyRobot {
            $(#[doc = $doc])*
            #[pyo3(signature = ($($arg,)+ *, out=None))]
            fn $name<'py>(
                &self,
                py: Python<'py>,
                $($arg: &Bound<'py, PyAny>,)+
                out: Option<&Bound<'py, PyAny>>,
            ) -> PyResult<Bound<'py, PyAny>> {
                guard(|| self.map_row_op::<$crate::algorithm::batch::$op>(py, &[$(($arg, stringify!($arg)),)+], out))
            }
        }
        $crate::python::declare::robot_methods!(@munch $section [$($entries,)* $crate::python::declare::StubEntry {
            class: "Robot",
            section: $section,
            decorators: "",
            name: stringify!($name),
            signature: concat!(
                "(self", $(", ", stringify!($arg), ": ArrayLike",)+
                ", *, out: Optional[FloatArray] = None) -> FloatArray"
            ),
            doc: concat!($($doc, "\n",)*),
        },] $($rest)*);
    };
    (@row_op scalar $section:literal [$($entries:expr,)*] $name:ident $op:ident { $($rest:tt)* }
        [$($arg:ident),+] [$(#[doc = $doc:literal])*]
    ) => {
        #[pyo3::pymethods]
        impl PyRobot {
            $(#[doc = $doc])*
            #[pyo3(signature = ($($arg),+))]
            fn $name<'py>(
                &self,
                py: Python<'py>,
                $($arg: &Bound<'py, PyAny>,)+
            ) -> PyResult<Bound<'py, PyAny>> {
                guard(|| self.map_row_op::<$crate::algorithm::batch::$op>(py, &[$(($arg, stringify!($arg)),)+], None))
            }
        }
        $crate::python::declare::robot_methods!(@munch $section [$($entries,)* $crate::python::declare::StubEntry {
            class: "Robot",
            section: $section,
            decorators: "",
            name: stringify!($name),
            signature: concat!(
                "(self", $(", ", stringify!($arg), ": ArrayLike",)+ ") -> Any"
            ),
            doc: concat!($($doc, "\n",)*),
        },] $($rest)*);
    };

    // a joint-space operation returning an array, with `out=`
    (@munch $section:literal [$($entries:expr,)*]
        $(#[doc = $doc:literal])*
        array fn $name:ident($($arg:ident),+) -> |$dof:ident| $shape:expr;
        kernel |$m:ident, $d:ident, $ins:ident, $o:ident| $body:block
        $($rest:tt)*
    ) => {
        #[pyo3::pymethods]
        impl PyRobot {
            $(#[doc = $doc])*
            #[pyo3(signature = ($($arg,)+ *, out=None))]
            fn $name<'py>(
                &self,
                py: Python<'py>,
                $($arg: &Bound<'py, PyAny>,)+
                out: Option<&Bound<'py, PyAny>>,
            ) -> PyResult<Bound<'py, PyAny>> {
                guard(|| {
                    let model = self.model();
                    let $dof = model.dof();
                    let item: &[usize] = &$shape;
                    self.map_joint_rows_in(
                        py,
                        &model,
                        &[$(($arg, stringify!($arg)),)+],
                        None,
                        item,
                        out,
                        |$m: &$crate::Model, $d: &mut $crate::Data, $ins: &[&[f64]], $o: &mut [f64]| -> $crate::Result<()> { $body },
                    )
                })
            }
        }
        robot_methods!(@munch $section [$($entries,)* $crate::python::declare::StubEntry {
            class: "Robot",
            section: $section,
            decorators: "",
            name: stringify!($name),
            signature: concat!(
                "(self", $(", ", stringify!($arg), ": ArrayLike",)+
                ", *, out: Optional[FloatArray] = None) -> FloatArray"
            ),
            doc: concat!($($doc, "\n",)*),
        },] $($rest)*);
    };

    // a joint-space operation with one number per row: a float, or (N,) for batches
    (@munch $section:literal [$($entries:expr,)*]
        $(#[doc = $doc:literal])*
        scalar fn $name:ident($($arg:ident),+);
        kernel |$m:ident, $d:ident, $ins:ident| $body:expr;
        $($rest:tt)*
    ) => {
        #[pyo3::pymethods]
        impl PyRobot {
            $(#[doc = $doc])*
            #[pyo3(signature = ($($arg),+))]
            fn $name<'py>(
                &self,
                py: Python<'py>,
                $($arg: &Bound<'py, PyAny>,)+
            ) -> PyResult<Bound<'py, PyAny>> {
                guard(|| {
                    let model = self.model();
                    self.map_joint_rows_in(
                        py,
                        &model,
                        &[$(($arg, stringify!($arg)),)+],
                        None,
                        &[],
                        None,
                        |$m: &$crate::Model, $d: &mut $crate::Data, $ins: &[&[f64]], out: &mut [f64]| -> $crate::Result<()> {
                            out[0] = $body;
                            Ok(())
                        },
                    )
                })
            }
        }
        robot_methods!(@munch $section [$($entries,)* $crate::python::declare::StubEntry {
            class: "Robot",
            section: $section,
            decorators: "",
            name: stringify!($name),
            signature: concat!(
                "(self", $(", ", stringify!($arg), ": ArrayLike",)+ ") -> Any"
            ),
            doc: concat!($($doc, "\n",)*),
        },] $($rest)*);
    };

    // any other method: the stub signature given, the body wrapped in `guard`
    (@munch $section:literal [$($entries:expr,)*]
        $(#[doc = $doc:literal])*
        $(@ $dec:ident)* stub $sig:literal;
        $(#[$attr:meta])*
        fn $name:ident $(<$($lt:lifetime),+>)? ($($params:tt)*) -> $ret:ty $body:block
        $($rest:tt)*
    ) => {
        #[pyo3::pymethods]
        impl PyRobot {
            $(#[doc = $doc])*
            $(#[$attr])*
            fn $name $(<$($lt),+>)? ($($params)*) -> $ret {
                guard(|| $body)
            }
        }
        robot_methods!(@munch $section [$($entries,)* $crate::python::declare::StubEntry {
            class: "Robot",
            section: $section,
            decorators: concat!($("@", stringify!($dec), "\n",)*),
            name: stringify!($name),
            signature: $sig,
            doc: concat!($($doc, "\n",)*),
        },] $($rest)*);
    };
}

pub(super) use robot_methods;

/// Declare properties of a class once: each entry gives the `#[getter]` (its body in `guard`),
/// optionally a `#[setter]` (`set fn ...`, its body in `guard`), and their `.pyi` entries
/// (`@property`, the Python type, the docstring; `@name.setter` and the value's Python type) in
/// the class's generated section `"file:Class"`. Produces one `#[pymethods]` block per getter
/// and per setter, and `const $stubs: &[StubEntry]` (listed in `python::__stub_entries__`).
///
/// ```ignore
/// getters! {
///     const STUBS_COUPLING; class PyCoupling as "Coupling"; section "lagrangian/coupling:Coupling";
///     /// Each equation involves only its own joint.
///     decoupled: bool as "bool" = |s| s.c.decoupled;
///     /// max over samples |c_ijk|, shape (n, n, n).
///     max_abs_christoffel<'py>(py): Bound<'py, PyAny> as "FloatArray" = |s| convert::array(py, ...);
///     /// The default end-effector frame (settable).
///     end_effector: String as "str" = |s| s.ee_name();
///     set fn set_end_effector(name: &str as "str") = |s| s.update_model(|m| m.set_end_effector(name));
/// }
/// ```
///
/// The first getter form returns the value (`Ok(value)` is added); the second, with the GIL
/// token, returns a `PyResult` itself. A setter returns `PyResult<()>`; its Rust name (with an
/// optional visibility, for Rust callers) is given, the Python name is the property's.
macro_rules! getters {
    (const $stubs:ident; class $cls:ident as $pycls:literal; section $section:literal; $($rest:tt)*) => {
        $crate::python::declare::getters!(@munch $stubs $cls $pycls $section [] $($rest)*);
    };
    (@munch $stubs:ident $cls:ident $pycls:literal $section:literal [$($entries:expr,)*]) => {
        /// This class's generated entries of the `.pyi` (see `python::declare`).
        pub(crate) const $stubs: &[$crate::python::declare::StubEntry] = &[$($entries,)*];
    };
    // with a setter (these two arms come first: without `set fn` they do not match)
    (@munch $stubs:ident $cls:ident $pycls:literal $section:literal [$($entries:expr,)*]
        $(#[doc = $doc:literal])*
        $name:ident: $t:ty as $pyt:literal = |$s:ident| $e:expr;
        set $svis:vis fn $set:ident($v:ident: $vt:ty as $pyvt:literal) = |$s2:ident| $se:expr;
        $($rest:tt)*
    ) => {
        $crate::python::declare::getters!(@get $cls [$($doc)*] $name $t, $s $e);
        $crate::python::declare::getters!(@set $cls $name [$svis] $set $v $vt, $s2 $se);
        $crate::python::declare::getters!(@munch $stubs $cls $pycls $section [$($entries,)*
            $crate::python::declare::getters!(@entry $pycls $section $name $pyt $($doc)*),
            $crate::python::declare::getters!(@set_entry $pycls $section $name $v $pyvt),] $($rest)*);
    };
    (@munch $stubs:ident $cls:ident $pycls:literal $section:literal [$($entries:expr,)*]
        $(#[doc = $doc:literal])*
        $name:ident<$lt:lifetime>($py:ident): $t:ty as $pyt:literal = |$s:ident| $e:expr;
        set $svis:vis fn $set:ident($v:ident: $vt:ty as $pyvt:literal) = |$s2:ident| $se:expr;
        $($rest:tt)*
    ) => {
        $crate::python::declare::getters!(@get_py $cls [$($doc)*] $name $lt $py $t, $s $e);
        $crate::python::declare::getters!(@set $cls $name [$svis] $set $v $vt, $s2 $se);
        $crate::python::declare::getters!(@munch $stubs $cls $pycls $section [$($entries,)*
            $crate::python::declare::getters!(@entry $pycls $section $name $pyt $($doc)*),
            $crate::python::declare::getters!(@set_entry $pycls $section $name $v $pyvt),] $($rest)*);
    };
    // read-only
    (@munch $stubs:ident $cls:ident $pycls:literal $section:literal [$($entries:expr,)*]
        $(#[doc = $doc:literal])*
        $name:ident: $t:ty as $pyt:literal = |$s:ident| $e:expr;
        $($rest:tt)*
    ) => {
        $crate::python::declare::getters!(@get $cls [$($doc)*] $name $t, $s $e);
        $crate::python::declare::getters!(@munch $stubs $cls $pycls $section [$($entries,)*
            $crate::python::declare::getters!(@entry $pycls $section $name $pyt $($doc)*),] $($rest)*);
    };
    (@munch $stubs:ident $cls:ident $pycls:literal $section:literal [$($entries:expr,)*]
        $(#[doc = $doc:literal])*
        $name:ident<$lt:lifetime>($py:ident): $t:ty as $pyt:literal = |$s:ident| $e:expr;
        $($rest:tt)*
    ) => {
        $crate::python::declare::getters!(@get_py $cls [$($doc)*] $name $lt $py $t, $s $e);
        $crate::python::declare::getters!(@munch $stubs $cls $pycls $section [$($entries,)*
            $crate::python::declare::getters!(@entry $pycls $section $name $pyt $($doc)*),] $($rest)*);
    };
    (@get $cls:ident [$($doc:literal)*] $name:ident $t:ty, $s:ident $e:expr) => {
        #[pyo3::pymethods]
        impl $cls {
            $(#[doc = $doc])*
            #[getter]
            fn $name(&self) -> PyResult<$t> {
                guard(|| {
                    let $s = self;
                    Ok($e)
                })
            }
        }
    };
    (@get_py $cls:ident [$($doc:literal)*] $name:ident $lt:lifetime $py:ident $t:ty, $s:ident $e:expr) => {
        #[pyo3::pymethods]
        impl $cls {
            $(#[doc = $doc])*
            #[getter]
            fn $name<$lt>(&self, $py: Python<$lt>) -> PyResult<$t> {
                guard(|| {
                    let $s = self;
                    $e
                })
            }
        }
    };
    (@set $cls:ident $name:ident [$svis:vis] $set:ident $v:ident $vt:ty, $s:ident $se:expr) => {
        #[pyo3::pymethods]
        impl $cls {
            #[setter($name)]
            $svis fn $set(&self, $v: $vt) -> PyResult<()> {
                guard(|| {
                    let $s = self;
                    $se
                })
            }
        }
    };
    (@entry $pycls:literal $section:literal $name:ident $pyt:literal $($doc:literal)*) => {
        $crate::python::declare::StubEntry {
            class: $pycls,
            section: $section,
            decorators: "@property\n",
            name: stringify!($name),
            signature: concat!("(self) -> ", $pyt),
            doc: concat!($($doc, "\n",)*),
        }
    };
    (@set_entry $pycls:literal $section:literal $name:ident $v:ident $pyvt:literal) => {
        $crate::python::declare::StubEntry {
            class: $pycls,
            section: $section,
            decorators: concat!("@", stringify!($name), ".setter\n"),
            name: stringify!($name),
            signature: concat!("(self, ", stringify!($v), ": ", $pyvt, ") -> None"),
            doc: "",
        }
    };
}

pub(super) use getters;
