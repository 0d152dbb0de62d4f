# B-spline basis of the path (Eq. 23) against a plain Cox-de Boor recursion and scipy goldens
# (bspline_golden.inc, regenerate with gen_bspline_golden.py).
rdv_add_cpputest(test_plan_bspline SOURCES test_plan_bspline.cpp LIBS rdv_fw_plan_opt LABELS plan)
