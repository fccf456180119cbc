"""rotblade.solvers"""
