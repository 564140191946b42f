"""A foreign Co-Simulation FMU for the interoperability test (built with pythonfmu, not by
this project's Rust FMI layer): a double integrator with gain,

    v' = gain · a,   x' = v,

integrated exactly for an input held constant over each communication step (zero-order hold):
v_{k+1} = v_k + gain·a_k·h,  x_{k+1} = x_k + v_k·h + gain·a_k·h²/2.

Build: ``pythonfmu build -f DoubleIntegrator.py -d <dir>`` (tests/python/test_foreign.py does).
"""

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class DoubleIntegrator(Fmi2Slave):
    author = "qddot tests"
    description = "Double integrator v' = gain*a, x' = v (exact for zero-order-hold input)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.a = 0.0
        self.gain = 1.0
        self.v = 0.0
        self.x = 0.0
        self.register_variable(Real("a", causality=Fmi2Causality.input, start=0.0))
        self.register_variable(
            Real("gain", causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable, start=1.0)
        )
        self.register_variable(Real("v", causality=Fmi2Causality.output))
        self.register_variable(Real("x", causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        h = step_size
        acc = self.gain * self.a
        self.x = self.x + self.v * h + 0.5 * acc * h * h
        self.v = self.v + acc * h
        return True
