"""hyperarm: boundary observers and boundary control of continuum arm segments by backstepping.

The names mirror the C++ library one to one (the headers in lib/include/hyperarm document both):
GoursatProblem, solve_goursat, Field1/Field2, PlantCoefficients, ObserverTarget, design_observer,
error_system_spectrum, SegmentSpec, ClosedLoop, simulate, TuningSpec, tune, load_config, ...
Enums are their names ('dirichlet', 'marching'), options are keyword arguments with the C++
defaults, `lambda` is spelled `lam`. Bad input raises ValueError naming the field; a numerical
failure is a status ('singular', 'inaccurate', ...) with a message, as in C++.

    >>> import hyperarm as ha
    >>> p = ha.GoursatProblem(L=1.0, edge='neumann', lam=-5.0, h=ha.Field1.affine(0.0, 2.5))
    >>> sol = ha.solve_goursat(p, method='high_order')
    >>> round(float(sol(0.7, 0.2)), 6) == round(ha.closed_form(p, 0.7, 0.2)[0], 6)
    True
"""
from ._core import *  # noqa: F401,F403
from ._core import __doc__ as _core_doc  # noqa: F401

__version__ = "0.1.0"
