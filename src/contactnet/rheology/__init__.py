"""Mean-field rheology models and fits on plain arrays (SPEC.md section 5).

Imports nothing from the rest of contactnet except :mod:`contactnet.errors`
and :mod:`contactnet._validation`.
"""
from .frictional_fraction import CallableFraction, ExponentialFraction
from .wyart_cates import (CriticalPoint, FlowCurve, Regime, SusceptibilityExponents, SusceptibilityFit,
                          WyartCates)
from .maron_pierce import MaronPierceFit, fit_maron_pierce, maron_pierce
from .wyart_cates_fit import FrictionalFractionFit, WyartCatesFit, fit_frictional_fraction, fit_wyart_cates
from .granular import GranularCriticalPoint, GranularFlowCurve, GranularPhaseDiagram
from .hydro1d import HydroResult, linear_growth_rates, simulate_hydrodynamic_1d
