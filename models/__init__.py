"""rotblade.models"""
