<?xml version=
