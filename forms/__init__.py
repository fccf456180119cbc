"""rotblade.forms"""
