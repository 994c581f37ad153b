//! A small demonstration model used by the export-layer tests: an integrator
//! x' = k·u (+ optional deliberate panic), with parameters of every type and a communication
//! step limit backed by a tunable parameter.

use fmi2::{CoSimModel, Context, ModelError, StepLimit, Values, fmu_state::f64s};
use model_description::{DefaultExperiment, ModelInfo, Variable};

model_description::variables! {
    /// Demo variables.
    pub enum DemoVar {
        /// `u`: Real input.
        U,
        /// `k`: tunable Real parameter in [-10, 10].
        K,
        /// `x0`: fixed Real parameter in [-100, 100].
        X0,
        /// `x`: Real output.
        X,
        /// `label`: fixed String parameter (empty makes exit of initialization fail).
        Label,
        /// `mode`: fixed Integer parameter in [1, 3].
        Mode,
        /// `flag`: fixed Boolean parameter.
        Flag,
        /// `panic_at`: doStep panics from this time on (negative: never).
        PanicAt,
        /// `x0_twice`: calculated parameter 2·x0.
        Calc,
        /// `h_max`: tunable, the largest communication step accepted (default: the largest
        /// finite value, i.e. no practical limit).
        HMax,
    }
}

fn declare(v: DemoVar) -> Variable {
    match v {
        DemoVar::U => Variable::input("u", 0.0, "1", "input rate"),
        DemoVar::K => Variable::parameter("k", 1.0, "1", "tunable gain")
            .tunable()
            .range(-10.0, 10.0),
        DemoVar::X0 => Variable::parameter("x0", 0.0, "m", "initial state").range(-100.0, 100.0),
        DemoVar::X => Variable::output("x", "m", "integrated state"),
        DemoVar::Label => Variable::parameter_string("label", "demo", "a string parameter"),
        DemoVar::Mode => {
            Variable::parameter_integer("mode", 1, "an integer parameter").range(1.0, 3.0)
        }
        DemoVar::Flag => Variable::parameter_boolean("flag", false, "a boolean parameter"),
        DemoVar::PanicAt => Variable::parameter(
            "panic_at",
            -1.0,
            "s",
            "panic in doStep at this time (test hook)",
        ),
        DemoVar::Calc => {
            Variable::calculated("x0_twice", "m", "2·x0, computed at exit of initialization")
        }
        DemoVar::HMax => Variable::parameter(
            "h_max",
            f64::MAX,
            "s",
            "largest communication step per fmi2DoStep",
        )
        .tunable()
        .range(f64::MIN_POSITIVE, f64::MAX),
    }
}

/// The demo model.
pub struct Demo {
    x: f64,
}

impl CoSimModel for Demo {
    fn model_info() -> ModelInfo {
        let mut cats = fmi2::STANDARD_LOG_CATEGORIES.to_vec();
        cats.push(model_description::LogCategory {
            name: "logDemo",
            description: "demo",
        });
        ModelInfo::from_handles(
            "Demo",
            "Demo",
            "Export-layer test model",
            "0.1",
            cats,
            DefaultExperiment {
                start_time: 0.0,
                stop_time: 1.0,
                tolerance: 1e-6,
                step_size: 0.1,
            },
            DemoVar::ALL,
            declare,
        )
        .expect("valid declaration")
    }

    fn step_limit() -> StepLimit {
        StepLimit::Parameter(DemoVar::HMax as u32)
    }

    fn instantiate(values: &Values, ctx: &Context<'_>) -> Result<Self, String> {
        // Test hook: a model that cannot be created (fmi2Instantiate must return NULL, logged).
        if ctx.instance_name.starts_with("fail-instantiate") {
            return Err(format!(
                "deliberate instantiate failure for '{}'",
                ctx.instance_name
            ));
        }
        // Lets the tests see which resource directory the layer resolved.
        if let Some(dir) = ctx.resource_dir {
            ctx.logger
                .event(&format!("resource directory: {}", dir.display()));
        }
        Ok(Demo {
            x: values.real(DemoVar::X0),
        })
    }

    fn initialization_outputs(&mut self, values: &mut Values, _ctx: &Context<'_>) {
        values.set_real(DemoVar::X, values.real(DemoVar::X0));
    }

    fn exit_initialization(
        &mut self,
        values: &mut Values,
        _ctx: &Context<'_>,
    ) -> Result<(), ModelError> {
        if values.string(DemoVar::Label).is_empty() {
            return Err(ModelError::error("label must not be empty"));
        }
        self.x = values.real(DemoVar::X0);
        values.set_real(DemoVar::X, self.x);
        values.set_real(DemoVar::Calc, 2.0 * self.x);
        Ok(())
    }

    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        _ctx: &Context<'_>,
    ) -> Result<(), ModelError> {
        let p = values.real(DemoVar::PanicAt);
        if p >= 0.0 && t >= p {
            panic!("deliberate test panic at t = {t}");
        }
        let next = self.x + h * values.real(DemoVar::K) * values.real(DemoVar::U);
        if next.abs() > 1e12 {
            // Far out of range: discard and ask the master to stop (fmi2Terminated).
            return Err(ModelError::terminate(format!(
                "x would reach {next}; stopping"
            )));
        }
        if next.abs() > 1e6 {
            return Err(ModelError::discard(format!("x would reach {next}")));
        }
        self.x = next;
        values.set_real(DemoVar::X, self.x);
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<u8>) {
        f64s::write(out, &[self.x]);
    }

    fn restore_state(
        &mut self,
        _values: &Values,
        _initialized: bool,
        data: &[u8],
        _ctx: &Context<'_>,
    ) -> Result<(), String> {
        let mut at = 0;
        let xs = f64s::read(data, &mut at)?;
        match xs.as_slice() {
            [x] if at == data.len() => {
                self.x = *x;
                Ok(())
            }
            _ => Err(format!("demo state must hold 1 value, got {}", xs.len())),
        }
    }
}
